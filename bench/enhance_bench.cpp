// Costs of the enhancement stage on a real 640x480 frame (Bonn crowd frame 0 from ../shared):
// the blur measure every frame pays, the stage on a sharp frame (the policy leaves it alone),
// and the deblurring of a frame blurred by a pan of 5, 10 and 20 px over the exposure, in the
// default 4 x 3 tiles, with the predicted kernels and refined ones (Enhance.refineKernel). Skipped,
// with a message, when ../shared is absent. Run with
// --benchmark_repetitions=10 --benchmark_report_aggregates_only=true for medians.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/enhance/blur_measure.hpp"
#include "stillslam/enhance/cepstral_streak.hpp"
#include "stillslam/enhance/motion_blur_kernel.hpp"
#include "stillslam/enhance/motion_deblur.hpp"
#include "stillslam/enhance/wiener_deconvolution.hpp"
#include "support/build_paths.hpp"

namespace {

using namespace stillslam;

std::filesystem::path frame_file() {
  return stillslam::test::shared_dir() / "data/bonn_crowd_f000-399/rgb/1548339819.87426.jpg";
}

cv::Mat bench_frame(benchmark::State& state) {
  cv::Mat frame = cv::imread(frame_file().string(), cv::IMREAD_COLOR);
  if (frame.empty()) {
    state.SkipWithError(("skipped: " + frame_file().string() +
                         " is absent (../shared is read-only data that CI provides)")
                            .c_str());
  }
  return frame;
}

// Bonn's colour camera; the depth is taken as 2 m everywhere.
const PinholeCamera kCamera(542.8, 542.6, 315.6, 237.8, 640, 480);

Vector6d pan_for(double pixels, const DeblurSettings& settings) {
  Vector6d velocity = Vector6d::Zero();
  velocity(0) = pixels * 2.0 / (kCamera.fx() * settings.exposure_ms * 1e-3);
  return velocity;
}

void BM_BlurMeasure(benchmark::State& state) {
  const cv::Mat frame = bench_frame(state);
  for (auto _ : state) {
    if (frame.empty()) {
      break;
    }
    benchmark::DoNotOptimize(measure_blur(frame));
  }
}
BENCHMARK(BM_BlurMeasure)->Unit(benchmark::kMillisecond);

void BM_EnhanceSharpFrame(benchmark::State& state) {
  const cv::Mat frame = bench_frame(state);
  DeblurSettings settings;
  settings.enabled = true;
  MotionDeblurrer deblurrer(kCamera, settings);
  const cv::Mat depth(480, 640, CV_32F, cv::Scalar(2.0F));
  int enhanced = 0;
  for (auto _ : state) {
    if (frame.empty()) {
      break;
    }
    enhanced += deblurrer.enhance(frame, depth, pan_for(10.0, settings)).enhanced ? 1 : 0;
  }
  state.counters["enhanced"] = enhanced;
}
BENCHMARK(BM_EnhanceSharpFrame)->Unit(benchmark::kMillisecond);

// range(0): the blur in pixels; range(1): 1 = Enhance.refineKernel (each tile's cepstral
// streak, the velocity refit, then the deconvolution), with a prediction that adds a turn about
// the optical axis (the wrong direction away from the centre) so the refit has work to do;
// 0 = the predicted kernels, with the exact velocity.
void BM_EnhanceBlurredFrame(benchmark::State& state) {
  const cv::Mat frame = bench_frame(state);
  if (frame.empty()) {
    for (auto _ : state) {
    }
    return;
  }
  DeblurSettings settings;
  settings.enabled = true;
  settings.refine_kernel = state.range(1) == 1;
  const double pixels = static_cast<double>(state.range(0));
  const auto velocity = pan_for(pixels, settings);
  const auto kernel =
      motion_blur_kernel(kCamera, {320.0, 240.0}, 2.0, velocity, settings.exposure_ms * 1e-3,
                         settings.kernel_samples, settings.max_kernel_px);
  const cv::Mat blurred = apply_psf(frame, kernel.psf);
  Vector6d predicted = velocity;
  if (settings.refine_kernel) {
    predicted(5) = 0.5 * pixels / (200.0 * settings.exposure_ms * 1e-3);  // rad/s about z
  }
  MotionDeblurrer deblurrer(kCamera, settings);
  const cv::Mat depth(480, 640, CV_32F, cv::Scalar(2.0F));
  int enhanced = 0;
  for (auto _ : state) {
    enhanced += deblurrer.enhance(blurred, depth, predicted).enhanced ? 1 : 0;
  }
  state.counters["enhanced"] = enhanced;
  state.counters["blur"] = measure_blur(blurred).value();
}
BENCHMARK(BM_EnhanceBlurredFrame)
    ->ArgsProduct({{5, 10, 20}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

// One tile's streak search (its power cepstrum and the rings around the prediction).
void BM_CepstralStreakTile(benchmark::State& state) {
  const cv::Mat frame = bench_frame(state);
  if (frame.empty()) {
    for (auto _ : state) {
    }
    return;
  }
  cv::Mat grey;
  cv::cvtColor(apply_psf(frame, linear_motion_blur_kernel({9.0, 4.0}).psf), grey,
               cv::COLOR_BGR2GRAY);
  cv::Mat tile;
  grey(cv::Rect(232, 152, 176, 176)).convertTo(tile, CV_32F);
  for (auto _ : state) {
    benchmark::DoNotOptimize(find_cepstral_streak(tile, {6.0, 6.0}, {}));
  }
}
BENCHMARK(BM_CepstralStreakTile)->Unit(benchmark::kMillisecond);

// One tile's deconvolution: a 4 x 3 tiling of 640 x 480 gives 160 x 160 tiles, 176 x 176 with
// their blending margins, deconvolved with a 10-px kernel's reach of context around them.
void BM_WienerTile(benchmark::State& state) {
  DeblurSettings settings;
  const auto kernel = motion_blur_kernel(kCamera, {320.0, 240.0}, 2.0, pan_for(10.0, settings),
                                         settings.exposure_ms * 1e-3, settings.kernel_samples,
                                         settings.max_kernel_px);
  const int reach = kernel.psf.cols;
  cv::Mat tile(176 + 2 * reach, 176 + 2 * reach, CV_32F);
  cv::randu(tile, 0.0, 255.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(wiener_deconvolve(tile, kernel.psf, settings.noise_to_signal, false));
  }
}
BENCHMARK(BM_WienerTile)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
