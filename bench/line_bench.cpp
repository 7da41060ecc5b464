// The line stage's parts, timed on real 640x480 Bonn crowd frames (200 and 201, people in
// view) from ../shared: the detectors with the mask cut and the limits
// (LineExtractor::detect_segments), the LBD descriptors of the kept segments (describe), the
// 3-D lines from depth (solve::line_from_depth, FrameBuilder::extract_lines' loop), and
// frame-to-frame matching. The point-line pose solve is in optimize_bench (BM_PointLinePose*).
// Skipped, with a message, when ../shared is absent. Issue 14's target: <= 8 ms median added
// per frame with the fast detector.
//
//   line_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/line_descriptor.hpp>

#include "stillslam/features/lbd_descriptor.hpp"
#include "stillslam/features/line_extractor.hpp"
#include "stillslam/features/line_matcher.hpp"
#include "stillslam/io/rgbd_dataset.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/solve/line_triangulation.hpp"
#include "stillslam/system/run_dataset.hpp"
#include "support/build_paths.hpp"

namespace {

using stillslam::LineDetectorKind;

std::filesystem::path sequence_dir() {
  return stillslam::test::shared_dir() / "data/bonn_crowd_f000-399";
}

struct BenchSequence {
  stillslam::Settings settings;
  std::vector<stillslam::RgbdFrame> frames;  // 200 and 201
};

// Loaded once; nullopt when ../shared is absent.
const std::optional<BenchSequence>& bench_sequence() {
  static const std::optional<BenchSequence> sequence = []() -> std::optional<BenchSequence> {
    const std::filesystem::path dir = sequence_dir();
    if (!std::filesystem::exists(dir / "rgb.txt")) {
      return std::nullopt;
    }
    BenchSequence loaded;
    loaded.settings = stillslam::load_settings(dir / "orbslam_settings.yaml").settings;
    const stillslam::RgbdDataset dataset = stillslam::RgbdDataset::open_tum(dir);
    const stillslam::RgbdImageExpectations expect =
        stillslam::rgbd_image_expectations(loaded.settings);
    loaded.frames = {dataset.load(200, expect), dataset.load(201, expect)};
    return loaded;
  }();
  return sequence;
}

// The sequence, or null after telling the benchmark why it is skipped.
const BenchSequence* sequence_or_skip(benchmark::State& state) {
  const std::optional<BenchSequence>& sequence = bench_sequence();
  if (!sequence) {
    state.SkipWithError(("skipped: " + sequence_dir().string() +
                         " is absent (../shared is read-only data that CI provides)")
                            .c_str());
    return nullptr;
  }
  return &*sequence;
}

stillslam::LineExtractor extractor_for(const BenchSequence& sequence, LineDetectorKind detector,
                                       int max_lines) {
  stillslam::LineExtractorSettings settings = sequence.settings.lines.extractor;
  settings.detector = detector;
  settings.max_lines = max_lines;
  return stillslam::LineExtractor(settings, sequence.settings.camera.camera);
}

void detect_with(benchmark::State& state, LineDetectorKind detector) {
  const BenchSequence* sequence = sequence_or_skip(state);
  if (sequence == nullptr) {
    return;
  }
  const stillslam::LineExtractor extractor =
      extractor_for(*sequence, detector, static_cast<int>(state.range(0)));
  std::size_t lines = 0;
  for (auto _ : state) {
    const stillslam::LineFeatures features = extractor.detect_segments(sequence->frames[0].grey);
    lines = features.size();
    benchmark::DoNotOptimize(features.keylines.data());
  }
  state.counters["lines"] = static_cast<double>(lines);
}

void describe_with(benchmark::State& state, LineDetectorKind detector) {
  const BenchSequence* sequence = sequence_or_skip(state);
  if (sequence == nullptr) {
    return;
  }
  const stillslam::LineExtractor extractor =
      extractor_for(*sequence, detector, static_cast<int>(state.range(0)));
  const cv::Mat& grey = sequence->frames[0].grey;
  const stillslam::LineFeatures segments = extractor.detect_segments(grey);
  for (auto _ : state) {
    stillslam::LineFeatures features = segments;
    extractor.describe(grey, features);
    benchmark::DoNotOptimize(features.descriptors.data);
  }
  state.counters["lines"] = static_cast<double>(segments.size());
}

void BM_LineDetectLsd(benchmark::State& state) {
  detect_with(state, LineDetectorKind::lsd);
}
void BM_LineDetectFld(benchmark::State& state) {
  detect_with(state, LineDetectorKind::fld);
}
// OpenCV contrib's LBD (line_descriptor::BinaryDescriptor::compute, which builds its own
// whole-image Gaussian pyramid and gradients), what describe used before
// features/lbd_descriptor: the baseline of the BM_LineDescribe* figures, in the same minutes.
void BM_LineDescribeOpenCvFld(benchmark::State& state) {
  const BenchSequence* sequence = sequence_or_skip(state);
  if (sequence == nullptr) {
    return;
  }
  const stillslam::LineExtractor extractor =
      extractor_for(*sequence, LineDetectorKind::fld, static_cast<int>(state.range(0)));
  const cv::Mat& grey = sequence->frames[0].grey;
  const stillslam::LineFeatures segments = extractor.detect_segments(grey);
  cv::line_descriptor::BinaryDescriptor::Params params;
  params.numOfOctave_ = 1;
  for (auto _ : state) {
    std::vector<cv::line_descriptor::KeyLine> keylines = segments.keylines;
    cv::Mat descriptors;
    cv::line_descriptor::BinaryDescriptor::createBinaryDescriptor(params)->compute(grey, keylines,
                                                                                   descriptors);
    benchmark::DoNotOptimize(descriptors.data);
  }
  state.counters["lines"] = static_cast<double>(segments.size());
}

// The shared part of describe: the level-0 gradient image that every FLD segment's LBD reads.
void BM_LineGradients(benchmark::State& state) {
  const BenchSequence* sequence = sequence_or_skip(state);
  if (sequence == nullptr) {
    return;
  }
  for (auto _ : state) {
    const stillslam::ImageGradients gradients =
        stillslam::ImageGradients::of(sequence->frames[0].grey);
    benchmark::DoNotOptimize(gradients.dx.data);
  }
}

void BM_LineDescribeLsd(benchmark::State& state) {
  describe_with(state, LineDetectorKind::lsd);
}
void BM_LineDescribeFld(benchmark::State& state) {
  describe_with(state, LineDetectorKind::fld);
}

// FrameBuilder::extract_lines' depth fit, every kept FLD segment.
void BM_LineFromDepthFld(benchmark::State& state) {
  const BenchSequence* sequence = sequence_or_skip(state);
  if (sequence == nullptr) {
    return;
  }
  const stillslam::LineExtractor extractor =
      extractor_for(*sequence, LineDetectorKind::fld, sequence->settings.lines.extractor.max_lines);
  const stillslam::RgbdFrame& frame = sequence->frames[0];
  const stillslam::LineFeatures features = extractor.detect_segments(frame.grey);
  const stillslam::solve::LineFromDepthSettings fit;  // FrameBuilder's, as the defaults
  int fitted = 0;
  for (auto _ : state) {
    fitted = 0;
    for (const stillslam::Segment2d& segment : features.segments) {
      fitted += stillslam::solve::line_from_depth(segment, frame.depth,
                                                  sequence->settings.camera.camera, fit)
                    ? 1
                    : 0;
    }
    benchmark::DoNotOptimize(fitted);
  }
  state.counters["lines"] = static_cast<double>(features.size());
  state.counters["fitted"] = fitted;
}

void match_with(benchmark::State& state, LineDetectorKind detector) {
  const BenchSequence* sequence = sequence_or_skip(state);
  if (sequence == nullptr) {
    return;
  }
  const stillslam::LineExtractor extractor =
      extractor_for(*sequence, detector, sequence->settings.lines.extractor.max_lines);
  const stillslam::LineFeatures a = extractor.extract(sequence->frames[0].grey);
  const stillslam::LineFeatures b = extractor.extract(sequence->frames[1].grey);
  std::size_t matches = 0;
  for (auto _ : state) {
    const auto result = stillslam::match_lines(a, b, sequence->settings.lines.matcher);
    matches = result.size();
    benchmark::DoNotOptimize(result.data());
  }
  state.counters["matches"] = static_cast<double>(matches);
}

void BM_LineMatchLsd(benchmark::State& state) {
  match_with(state, LineDetectorKind::lsd);
}
void BM_LineMatchFld(benchmark::State& state) {
  match_with(state, LineDetectorKind::fld);
}

}  // namespace

// The argument is max_lines (150 is the default): the descriptors' cost grows with it.
BENCHMARK(BM_LineDetectLsd)->Arg(150)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LineDetectFld)->Arg(150)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LineDescribeLsd)->Arg(50)->Arg(150)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LineDescribeFld)->Arg(50)->Arg(150)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LineGradients)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LineDescribeOpenCvFld)->Arg(50)->Arg(150)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LineFromDepthFld)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LineMatchLsd)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LineMatchFld)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
