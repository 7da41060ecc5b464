// ORB extraction and matching timings on a real 640x480 frame (7-Scenes redkitchen frame 0 from
// ../shared; a synthetic texture when ../shared is absent, announced on stderr), with OpenCV's
// cv::ORB (1000 features) on the same frame as the reference.
//
//   feature_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/features/orb_extractor.hpp"
#include "stillslam/features/orb_matcher.hpp"
#include "support/build_paths.hpp"

namespace {

cv::Mat synthetic_frame() {
  cv::Mat noise(480, 640, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat smooth;
  cv::GaussianBlur(noise, smooth, cv::Size(0, 0), 2.0);
  cv::normalize(smooth, smooth, 0, 255, cv::NORM_MINMAX);
  return smooth;
}

// Read by each benchmark before its timed loop.
cv::Mat bench_frame() {
  const auto file =
      stillslam::test::shared_dir() / "data/7scenes_redkitchen_f000-599/rgb/frame-000000.color.jpg";
  cv::Mat grey = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (grey.empty()) {
    std::cerr << "feature_bench: " << file.string()
              << " is absent; timing a synthetic 640x480 texture instead\n";
    grey = synthetic_frame();
  }
  return grey;
}

void extract_with(benchmark::State& state, stillslam::FastThresholdMode mode) {
  stillslam::OrbExtractorSettings settings;
  settings.threshold_mode = mode;
  const stillslam::OrbExtractor extractor(settings);
  const cv::Mat frame = bench_frame();
  std::size_t features = 0;
  for (auto _ : state) {
    const stillslam::OrbFeatures result = extractor.extract(frame);
    features = result.size();
    benchmark::DoNotOptimize(result.descriptors.data);
  }
  state.counters["features"] = static_cast<double>(features);
}

void BM_OrbExtractFixed(benchmark::State& state) {
  extract_with(state, stillslam::FastThresholdMode::fixed);
}
void BM_OrbExtractAdaptive(benchmark::State& state) {
  extract_with(state, stillslam::FastThresholdMode::adaptive);
}

void BM_OpenCvOrb1000(benchmark::State& state) {
  const cv::Ptr<cv::ORB> orb = cv::ORB::create(1000);
  const cv::Mat frame = bench_frame();
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  for (auto _ : state) {
    orb->detectAndCompute(frame, cv::noArray(), keypoints, descriptors);
    benchmark::DoNotOptimize(descriptors.data);
  }
  state.counters["features"] = static_cast<double>(keypoints.size());
}

void BM_BruteForceMatch1000x1000(benchmark::State& state) {
  // Two sets of 1000 descriptors from the real frame and a slightly blurred copy of it, so the
  // ratio test and thresholds see realistic distance distributions.
  const stillslam::OrbExtractor extractor;
  const cv::Mat frame = bench_frame();
  cv::Mat blurred;
  cv::GaussianBlur(frame, blurred, cv::Size(3, 3), 0.8);
  const stillslam::OrbFeatures a = extractor.extract(frame);
  const stillslam::OrbFeatures b = extractor.extract(blurred);
  std::size_t matches = 0;
  for (auto _ : state) {
    const auto result = stillslam::match_brute_force(a, b);
    matches = result.size();
    benchmark::DoNotOptimize(result.data());
  }
  state.counters["query"] = static_cast<double>(a.size());
  state.counters["train"] = static_cast<double>(b.size());
  state.counters["matches"] = static_cast<double>(matches);
}

// Extraction runs on several threads (ours: TBB over levels; cv::ORB: OpenCV's pool), so the CPU
// column counts the whole process: on a shared, loaded machine it is the stable measure of work,
// while wall time also includes waiting for a core.
BENCHMARK(BM_OrbExtractFixed)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_OrbExtractAdaptive)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_OpenCvOrb1000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_BruteForceMatch1000x1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
