// The sequence benchmark: whole-system runs over the real sequences in ../shared/data (and any
// TUM-layout folder given), printed as a table of accuracy (ATE RMSE / SD, RPE per second) and
// speed (median and p95 ms per frame per stage, throughput). Deterministic mode by default so
// numbers reproduce; --realtime measures the threaded system.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "stillslam/eval/ate.hpp"
#include "stillslam/eval/rpe.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/system/sequence_runner.hpp"
#include "stillslam/system/tracker_factory.hpp"
#include "stillslam/util/error.hpp"

namespace {

namespace fs = std::filesystem;
using namespace stillslam;

struct Row {
  std::string sequence;
  std::string tracker;
  std::size_t frames = 0;
  std::size_t tracked = 0;
  double ate_rmse = 0.0;
  double ate_std = 0.0;
  double rpe_translation = 0.0;
  double rpe_rotation = 0.0;
  double fps = 0.0;
  std::map<std::string, TimingSummary> stages;
  std::string keypoint_precision = "-";  // of the keypoints called dynamic, vs ground-truth masks
  std::string keypoint_recall = "-";
};

Row run_one(const fs::path& dataset_dir, const std::string& tracker_name, bool deterministic,
            const std::vector<std::string>& overrides) {
  SettingsLoadResult loaded = load_settings(dataset_dir / "orbslam_settings.yaml");
  Settings& settings = loaded.settings;
  // "slam:STRATEGY" runs the SLAM system with that dynamic-feature strategy.
  auto all_overrides = overrides;
  const auto colon = tracker_name.find(':');
  all_overrides.push_back("Run.tracker=" + tracker_name.substr(0, colon));
  if (colon != std::string::npos) {
    all_overrides.push_back("Dynamics.strategy=" + tracker_name.substr(colon + 1));
  }
  apply_overrides(settings, all_overrides);
  const RgbdDataset dataset = RgbdDataset::open_tum(dataset_dir);
  const RgbdImageExpectations expect{
      settings.camera.camera.width(), settings.camera.camera.height(),
      settings.depth.depth_map_factor, settings.camera.colour_order_rgb};
  auto tracker = make_tracker(settings, deterministic,
                              resolve_vocabulary_file(settings, STILLSLAM_DEFAULT_VOCABULARY));
  RunOptions options;
  options.prefetch_frames = static_cast<std::size_t>(settings.run.prefetch_frames);
  options.ground_truth_masks = GroundTruthMasks::find(dataset_dir);
  const RunOutput output = run_sequence(TumFrameSequence(dataset, expect), *tracker, options);

  Row row;
  row.sequence = dataset_dir.filename().string();
  row.tracker = tracker_name;
  row.frames = output.statistics.frames().size();
  row.tracked = output.statistics.count(TrackingState::ok);
  row.fps = static_cast<double>(row.frames) / output.statistics.wall_seconds();
  row.stages = output.statistics.stage_summaries();
  const nlohmann::json dynamics = output.statistics.dynamics_json();
  if (dynamics.is_object() && dynamics.contains("ground_truth")) {
    const auto& truth = dynamics["ground_truth"];
    if (!truth["precision"].is_null()) {
      row.keypoint_precision = fmt::format("{:.3f}", truth["precision"].get<double>());
    }
    if (!truth["recall"].is_null()) {
      row.keypoint_recall = fmt::format("{:.3f}", truth["recall"].get<double>());
    }
  }
  if (dataset.ground_truth() && output.trajectory.size() >= 2) {
    const AteResult ate = compute_ate(*dataset.ground_truth(), output.trajectory);
    const RpeResult rpe = compute_rpe(*dataset.ground_truth(), output.trajectory);
    row.ate_rmse = ate.statistics.rmse;
    row.ate_std = ate.statistics.std;
    row.rpe_translation = rpe.translation.rmse;
    row.rpe_rotation = rpe.rotation_degrees.rmse;
  }
  return row;
}

void print_table(const std::vector<Row>& rows) {
  std::cout
      << "| sequence | tracker | tracked | ATE RMSE [m] | ATE SD [m] | RPE [m/s] | RPE [deg/s] "
         "| dyn. keypoint precision | recall | fps | per-stage ms: median / p95 |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : rows) {
    std::string stages;
    for (const auto& [stage, summary] : row.stages) {
      stages += fmt::format("{} {:.1f}/{:.1f}; ", stage, summary.median, summary.p95);
    }
    std::cout << fmt::format(
        "| {} | {} | {}/{} | {:.4f} | {:.4f} | {:.4f} | {:.3f} | {} | {} | {:.1f} | {} |\n",
        row.sequence, row.tracker, row.tracked, row.frames, row.ate_rmse, row.ate_std,
        row.rpe_translation, row.rpe_rotation, row.keypoint_precision, row.keypoint_recall, row.fps,
        stages);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"stillslam sequence benchmark: accuracy and speed over whole sequences"};
  fs::path shared = STILLSLAM_SHARED_DIR_DEFAULT;
  std::vector<std::string> sequences = {"data/7scenes_redkitchen_f000-599",
                                        "data/bonn_crowd_f000-399"};
  std::vector<fs::path> extra;
  std::vector<std::string> trackers = {"slam:combined", "slam:none", "rgbd-odometry"};
  std::vector<std::string> overrides;
  bool realtime = false;
  app.add_option("--shared", shared, "the shared/ folder");
  app.add_option("--sequences", sequences, "sequences relative to --shared");
  app.add_option("--dataset", extra,
                 "further TUM-layout folders (e.g. from `stillslam synth`, or dynaug sequences: "
                 "their masks.txt scores the dynamic keypoints)");
  app.add_option("--trackers", trackers,
                 "trackers to compare: slam[:STRATEGY] (none, yolov7_epipolar, ypl, mobility, "
                 "combined) or rgbd-odometry");
  app.add_option("--set", overrides, "settings overrides KEY=VALUE for every run");
  app.add_flag("--realtime", realtime, "threaded mode instead of deterministic");
  CLI11_PARSE(app, argc, argv);

  std::vector<fs::path> datasets;
  for (const auto& sequence : sequences) {
    if (fs::exists(shared / sequence)) {
      datasets.push_back(shared / sequence);
    } else {
      std::cerr << "skipped: " << (shared / sequence).string() << " is absent\n";
    }
  }
  datasets.insert(datasets.end(), extra.begin(), extra.end());
  try {
    std::vector<Row> rows;
    for (const auto& dataset : datasets) {
      for (const auto& tracker : trackers) {
        std::cerr << "running " << tracker << " on " << dataset.string() << "\n";
        rows.push_back(run_one(dataset, tracker, !realtime, overrides));
      }
    }
    print_table(rows);
  } catch (const Error& error) {
    std::cerr << "sequence_bench: error: " << error.what() << "\n";
    return 2;
  }
  return 0;
}
