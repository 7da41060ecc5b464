// Line extraction timings on a real 640x480 frame (7-Scenes redkitchen frame 0 from ../shared,
// the frame feature_bench times ORB on): LSD (the paper's detector, 2 octaves) and
// FastLineDetector, each alone and with the masking, limits and LBD descriptors of
// LineExtractor::extract, and frame-to-frame matching. Skipped, with a message, when ../shared
// is absent. Issue 14's target: <= 8 ms median for the fast detector with descriptors.
// BM_*DetectOnly time the OpenCV detectors as LineExtractor configures them, without masking,
// limits or descriptors.
//
//   line_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/line_descriptor.hpp>
#include <opencv2/ximgproc/fast_line_detector.hpp>

#include "stillslam/features/line_extractor.hpp"
#include "stillslam/features/line_matcher.hpp"

namespace {

using stillslam::LineDetectorKind;

std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("STILLSLAM_SHARED_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return STILLSLAM_SHARED_DIR_DEFAULT;
}

const std::filesystem::path& frame_file(int index) {
  static const std::filesystem::path files[] = {
      shared_dir() / "data/7scenes_redkitchen_f000-599/rgb/frame-000000.color.jpg",
      shared_dir() / "data/7scenes_redkitchen_f000-599/rgb/frame-000001.color.jpg"};
  return files[index];
}

// The frame, or empty after telling the benchmark why it is skipped.
cv::Mat bench_frame(benchmark::State& state, int index = 0) {
  cv::Mat grey = cv::imread(frame_file(index).string(), cv::IMREAD_GRAYSCALE);
  if (grey.empty()) {
    state.SkipWithError(("skipped: " + frame_file(index).string() +
                         " is absent (../shared is read-only data that CI provides)")
                            .c_str());
  }
  return grey;
}

stillslam::LineExtractorSettings settings_for(LineDetectorKind detector) {
  stillslam::LineExtractorSettings settings;
  settings.detector = detector;
  return settings;
}

void extract_with(benchmark::State& state, LineDetectorKind detector) {
  const cv::Mat frame = bench_frame(state);
  if (frame.empty()) {
    return;
  }
  stillslam::LineExtractorSettings settings = settings_for(detector);
  settings.max_lines = static_cast<int>(state.range(0));
  const stillslam::LineExtractor extractor(settings);
  std::size_t lines = 0;
  for (auto _ : state) {
    const stillslam::LineFeatures features = extractor.extract(frame);
    lines = features.size();
    benchmark::DoNotOptimize(features.descriptors.data);
  }
  state.counters["lines"] = static_cast<double>(lines);
}

void BM_LineExtractLsdLbd(benchmark::State& state) {
  extract_with(state, LineDetectorKind::lsd);
}
void BM_LineExtractFldLbd(benchmark::State& state) {
  extract_with(state, LineDetectorKind::fld);
}

// The detectors alone, as LineExtractor configures them.
void BM_LsdDetectOnly(benchmark::State& state) {
  const cv::Mat frame = bench_frame(state);
  if (frame.empty()) {
    return;
  }
  const stillslam::LineExtractorSettings settings = settings_for(LineDetectorKind::lsd);
  const auto lsd = cv::line_descriptor::LSDDetector::createLSDDetector();
  std::vector<cv::line_descriptor::KeyLine> keylines;
  for (auto _ : state) {
    keylines.clear();
    lsd->detect(frame, keylines, settings.lsd_scale, settings.lsd_octaves);
    benchmark::DoNotOptimize(keylines.data());
  }
  state.counters["lines"] = static_cast<double>(keylines.size());
}

void BM_FldDetectOnly(benchmark::State& state) {
  const cv::Mat frame = bench_frame(state);
  if (frame.empty()) {
    return;
  }
  const stillslam::LineExtractorSettings settings = settings_for(LineDetectorKind::fld);
  const auto fld = cv::ximgproc::createFastLineDetector(
      static_cast<int>(settings.min_length), static_cast<float>(settings.fld_distance_threshold),
      settings.fld_canny_low, settings.fld_canny_high, settings.fld_canny_aperture,
      settings.fld_merge);
  std::vector<cv::Vec4f> lines;
  for (auto _ : state) {
    fld->detect(frame, lines);
    benchmark::DoNotOptimize(lines.data());
  }
  state.counters["lines"] = static_cast<double>(lines.size());
}

void match_with(benchmark::State& state, LineDetectorKind detector) {
  const cv::Mat first = bench_frame(state, 0);
  const cv::Mat second = first.empty() ? cv::Mat() : bench_frame(state, 1);
  if (second.empty()) {
    return;
  }
  const stillslam::LineExtractor extractor(settings_for(detector));
  const stillslam::LineFeatures a = extractor.extract(first);
  const stillslam::LineFeatures b = extractor.extract(second);
  std::size_t matches = 0;
  for (auto _ : state) {
    const auto result = stillslam::match_lines(a, b);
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

// The argument is max_lines: LBD costs about 0.1 ms per line on top of ~2 ms for its gradient
// pyramid, so the count limit sets most of the price of the descriptors. 150 is the default.
BENCHMARK(BM_LineExtractLsdLbd)->Arg(50)->Arg(150)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LineExtractFldLbd)->Arg(50)->Arg(150)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LsdDetectOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FldDetectOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LineMatchLsd)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LineMatchFld)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
