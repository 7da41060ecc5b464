// The soak benchmark: tens of thousands of frames through the real-time (threaded) system, made
// by replaying one TUM-layout sequence — best a closed loop, `stillslam synth --scenario loop
// --loop-revisit 0`, so the camera keeps revisiting the same room — again and again with
// timestamps that go on counting. Every --sample-every frames it records the process's resident
// memory (VmRSS), the map's size and the median time per frame since the last sample; the
// samples and a summary go to a JSON file. A long-running robot needs all three to level off:
// a revisited place must not grow the map, memory must not creep, frames must not slow down.
//
// The replay lives here rather than as a `run` option: it exists to measure the process from the
// inside (RSS, map size per sample), which only an in-process driver can do.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "stillslam/io/frame_prefetcher.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/system.hpp"
#include "stillslam/system/run_dataset.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/process_memory.hpp"
#include "stillslam/util/stopwatch.hpp"

namespace {

namespace fs = std::filesystem;
using namespace stillslam;

double median(std::vector<double> values) {
  if (values.empty()) {
    return 0.0;
  }
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

struct Sample {
  std::size_t frame = 0;  // frames fed so far
  double rss_mib = 0.0;
  double median_ms = 0.0;  // of the frames since the previous sample
  std::size_t lost = 0;    // frames since the previous sample that were not tracked
  std::map<std::string, double> counters;
};

nlohmann::json to_json(const Sample& sample) {
  nlohmann::json json = {{"frame", sample.frame},
                         {"rss_mib", sample.rss_mib},
                         {"median_ms", sample.median_ms},
                         {"lost", sample.lost}};
  for (const auto& [name, value] : sample.counters) {
    json[name] = value;
  }
  return json;
}

// The sample closest to `fraction` of the run (by frame).
const Sample& sample_at(const std::vector<Sample>& samples, double fraction) {
  const double frame = fraction * static_cast<double>(samples.back().frame);
  return *std::min_element(samples.begin(), samples.end(), [frame](const auto& a, const auto& b) {
    return std::abs(static_cast<double>(a.frame) - frame) <
           std::abs(static_cast<double>(b.frame) - frame);
  });
}

struct Options {
  fs::path dataset;
  fs::path settings;
  fs::path out = "soak.json";
  std::size_t frames = 20000;
  std::size_t sample_every = 250;
  std::vector<std::string> overrides;
};

int soak(const Options& options) {
  const RgbdDataset dataset = RgbdDataset::open_tum(options.dataset);
  const fs::path settings_file =
      options.settings.empty() ? options.dataset / "orbslam_settings.yaml" : options.settings;
  std::vector<std::string> overrides = {"Dynamics.strategy=none"};  // no detector, no models
  overrides.insert(overrides.end(), options.overrides.begin(), options.overrides.end());
  SettingsLoadResult loaded = load_settings(settings_file);
  apply_overrides(loaded.settings, overrides);
  const Settings& settings = loaded.settings;
  const RgbdImageExpectations expect = rgbd_image_expectations(settings);
  SystemOptions system_options;  // not deterministic: the real-time, threaded system
  system_options.overrides = overrides;
  System slam(settings_file, system_options);

  // Pass p replays frame i at its own timestamp plus p passes, a pass being the sequence's
  // length in frame intervals: the first frame of a pass follows the last of the one before by
  // one interval.
  const std::size_t length = dataset.size();
  const double first = dataset.record(0).timestamp;
  const double interval =
      length > 1 ? (dataset.record(length - 1).timestamp - first) / static_cast<double>(length - 1)
                 : 1.0 / 30.0;
  const double pass_seconds = static_cast<double>(length) * interval;
  FramePrefetcher frames(
      [&](std::size_t index) -> LoadedFrame {
        RgbdFrame frame = dataset.load(index % length, expect);
        frame.index = index;
        frame.timestamp += static_cast<double>(index / length) * pass_seconds;
        return frame;
      },
      0, options.frames, 4);

  std::vector<Sample> samples;
  std::vector<double> all_ms;
  all_ms.reserve(options.frames);
  std::vector<double> since_sample_ms;
  std::size_t lost_since_sample = 0;
  const auto take_sample = [&](std::size_t fed) {
    samples.push_back(
        {fed, resident_mib(), median(since_sample_ms), lost_since_sample, slam.counters()});
    const Sample& sample = samples.back();
    fmt::print(
        "frame {:6d}  rss {:7.1f} MiB  keyframes {:5.0f} ({:5.0f} made)  landmarks {:6.0f}"
        "  loops {:3.0f}  median {:6.2f} ms  lost {}\n",
        sample.frame, sample.rss_mib, sample.counters.at("keyframes"),
        sample.counters.at("keyframes_created"), sample.counters.at("landmarks"),
        sample.counters.at("loops_closed"), sample.median_ms, sample.lost);
    std::fflush(stdout);
    since_sample_ms.clear();
    lost_since_sample = 0;
  };

  const Stopwatch wall;
  take_sample(0);
  std::size_t fed = 0;
  while (auto loaded = frames.next()) {
    const RgbdFrame& frame = std::get<RgbdFrame>(*loaded);
    const Stopwatch clock;
    const TrackedFrame tracked = slam.track_rgbd(frame.colour, frame.depth, frame.timestamp);
    const double ms = clock.elapsed_ms();
    all_ms.push_back(ms);
    since_sample_ms.push_back(ms);
    lost_since_sample += tracked.state == TrackingState::ok ? 0 : 1;
    if (++fed % options.sample_every == 0 || fed == options.frames) {
      take_sample(fed);
    }
  }
  const double wall_seconds = wall.elapsed_ms() / 1000.0;
  slam.shutdown();

  // Start and end: the first and the last tenth of the frames.
  const std::size_t tenth = std::max<std::size_t>(1, all_ms.size() / 10);
  const double start_ms =
      median({all_ms.begin(), all_ms.begin() + static_cast<std::ptrdiff_t>(tenth)});
  const double end_ms = median({all_ms.end() - static_cast<std::ptrdiff_t>(tenth), all_ms.end()});
  const Sample& half = sample_at(samples, 0.5);
  const double rss_growth_last_half = samples.back().rss_mib / half.rss_mib - 1.0;
  nlohmann::json summary = {{"dataset", options.dataset.string()},
                            {"sequence_frames", length},
                            {"frames", fed},
                            {"wall_seconds", wall_seconds},
                            {"rss_mib",
                             {{"25%", sample_at(samples, 0.25).rss_mib},
                              {"50%", half.rss_mib},
                              {"75%", sample_at(samples, 0.75).rss_mib},
                              {"100%", samples.back().rss_mib}}},
                            {"rss_growth_last_half", rss_growth_last_half},
                            {"median_ms_first_tenth", start_ms},
                            {"median_ms_last_tenth", end_ms},
                            {"end_over_start", end_ms / start_ms},
                            {"counters_after_shutdown", slam.counters()}};
  nlohmann::json samples_json = nlohmann::json::array();
  for (const Sample& sample : samples) {
    samples_json.push_back(to_json(sample));
  }
  write_file_atomically(options.out,
                        nlohmann::json{{"summary", summary}, {"samples", samples_json}}.dump(2));
  fmt::print(
      "{} frames in {:.0f} s; RSS {:.1f} -> {:.1f} MiB over the last half ({:+.1f} %); "
      "median ms per frame {:.2f} (first tenth) -> {:.2f} (last tenth), x{:.2f}; {}\n",
      fed, wall_seconds, half.rss_mib, samples.back().rss_mib, 100.0 * rss_growth_last_half,
      start_ms, end_ms, end_ms / start_ms, options.out.string());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"stillslam soak benchmark: one sequence replayed through the real-time system"};
  Options options;
  app.add_option("--dataset", options.dataset, "TUM-layout sequence to replay")->required();
  app.add_option("--settings", options.settings,
                 "settings file (default DATASET/orbslam_settings.yaml)");
  app.add_option("--frames", options.frames, "frames to feed in all")->capture_default_str();
  app.add_option("--sample-every", options.sample_every, "frames between samples")
      ->capture_default_str();
  app.add_option("--out", options.out, "samples and summary (JSON)")->capture_default_str();
  app.add_option("--set", options.overrides, "settings override KEY=VALUE (repeatable)");
  CLI11_PARSE(app, argc, argv);
  try {
    return soak(options);
  } catch (const std::exception& error) {
    std::cerr << "soak_bench: " << error.what() << '\n';
    return 1;
  }
}
