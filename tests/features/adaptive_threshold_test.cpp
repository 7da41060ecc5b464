#include "stillslam/features/adaptive_threshold.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace stillslam {
namespace {

std::vector<double> histogram_with(std::initializer_list<std::pair<int, double>> bins) {
  std::vector<double> histogram(256, 0.0);
  for (const auto& [level, count] : bins) {
    histogram[level] = count;
  }
  return histogram;
}

TEST(KswEntropy, CurveMatchesHandComputedValues) {
  // Counts 2, 1, 1 at grey levels 50, 100, 200 (p = 1/2, 1/4, 1/4).
  const std::vector<double> curve =
      ksw_entropy_curve(histogram_with({{50, 2}, {100, 1}, {200, 1}}));
  // t < 50: S1 empty -> undefined.
  EXPECT_TRUE(std::isnan(curve[0]));
  EXPECT_TRUE(std::isnan(curve[49]));
  // t in [50, 99]: S1 = {1} (H = 0), S2 = {1/2, 1/2} (H = ln 2).
  EXPECT_NEAR(curve[50], std::log(2.0), 1e-12);
  EXPECT_NEAR(curve[99], std::log(2.0), 1e-12);
  // t in [100, 199]: S1 = {2/3, 1/3}, S2 = {1} (H = 0).
  const double h1 = -(2.0 / 3.0 * std::log(2.0 / 3.0) + 1.0 / 3.0 * std::log(1.0 / 3.0));
  EXPECT_NEAR(curve[100], h1, 1e-12);
  EXPECT_NEAR(curve[199], h1, 1e-12);
  // t >= 200: S2 empty.
  EXPECT_TRUE(std::isnan(curve[200]));
  EXPECT_TRUE(std::isnan(curve[255]));
}

TEST(KswEntropy, ExtremesAndGlobalThresholdOfEq6) {
  const KswExtremes extremes = ksw_entropy_extremes(histogram_with({{50, 2}, {100, 1}, {200, 1}}));
  ASSERT_TRUE(extremes.valid);
  EXPECT_EQ(extremes.t_max, 50);   // ln 2 = 0.693, the first level of the maximal plateau
  EXPECT_EQ(extremes.t_min, 100);  // 0.637, the first level of the minimal plateau
  EXPECT_NEAR(global_threshold(extremes, 0.2, 20.0), 0.2 * 50.0, 1e-12);
}

TEST(KswEntropy, FourEqualLevelsPeakInTheMiddle) {
  // p = 1/4 each at 10, 20, 30, 40: the even split t in [20, 29] gives ln 2 + ln 2 (maximum),
  // t in [10, 19] and [30, 39] give ln 3 (ties: the lower one is T_min).
  const KswExtremes extremes =
      ksw_entropy_extremes(histogram_with({{10, 1}, {20, 1}, {30, 1}, {40, 1}}));
  ASSERT_TRUE(extremes.valid);
  EXPECT_EQ(extremes.t_max, 20);
  EXPECT_NEAR(extremes.h_max, 2.0 * std::log(2.0), 1e-12);
  EXPECT_EQ(extremes.t_min, 10);
  EXPECT_NEAR(extremes.h_min, std::log(3.0), 1e-12);
}

TEST(KswEntropy, ConstantImageHasNoValidSplitAndFallsBack) {
  const KswExtremes extremes = ksw_entropy_extremes(histogram_with({{128, 1000}}));
  EXPECT_FALSE(extremes.valid);
  EXPECT_EQ(global_threshold(extremes, 0.2, 20.0), 20.0);
  EXPECT_FALSE(ksw_entropy_extremes(std::vector<double>(256, 0.0)).valid);
}

TEST(LocalContrastThreshold, Eq7OnAHandMadePatch) {
  // 3 x 3 patch; sorted values 10 20 30 40 50 60 70 80 90, mean 50.
  const cv::Mat patch = (cv::Mat_<std::uint8_t>(3, 3) << 90, 10, 50, 20, 80, 30, 60, 40, 70);
  // n = 2 brightest: (90 + 80) / 2 = 85; m = 3 darkest: (10 + 20 + 30) / 3 = 20.
  EXPECT_NEAR(local_contrast_threshold(patch, 2, 3, 0.5), 0.5 * (85.0 - 20.0) / 50.0, 1e-12);
  // n, m larger than the patch: both means become the patch mean, T_l = 0.
  EXPECT_NEAR(local_contrast_threshold(patch, 100, 100, 0.5), 0.0, 1e-12);
  EXPECT_EQ(local_contrast_threshold(cv::Mat::zeros(4, 4, CV_8UC1), 2, 2, 1.0), 0.0);
}

TEST(FastThresholdPolicy, FixedModeUsesOrbSlamThresholds) {
  OrbExtractorSettings settings;
  const cv::Mat grey(100, 100, CV_8UC1, cv::Scalar(80));
  const FastThresholdPolicy policy(settings, grey);
  const CellFastThresholds thresholds = policy.for_cell(grey, {50, 50});
  EXPECT_EQ(thresholds.initial, 20);
  EXPECT_EQ(thresholds.fallback, 7);
}

TEST(FastThresholdPolicy, AdaptiveModeFollowsLocalContrastWithinTheClamp) {
  OrbExtractorSettings settings;
  settings.threshold_mode = FastThresholdMode::adaptive;
  // Left half a flat grey 100 with a faint checkerboard (±4), right half strong (0 / 200).
  cv::Mat grey(120, 240, CV_8UC1);
  for (int y = 0; y < grey.rows; ++y) {
    for (int x = 0; x < grey.cols; ++x) {
      const bool dark = ((x / 4) + (y / 4)) % 2 == 0;
      grey.at<std::uint8_t>(y, x) = x < 120 ? (dark ? 96 : 104) : (dark ? 0 : 200);
    }
  }
  const FastThresholdPolicy policy(settings, grey);
  const AdaptiveThresholdSettings& adaptive = settings.adaptive;
  const KswExtremes extremes = ksw_entropy_extremes(grey_histogram(grey));
  const double t_g = adaptive.global_scale * std::abs(extremes.t_max - extremes.t_min);
  EXPECT_NEAR(policy.global(), t_g, 1e-12);

  // Faint side: T_l Ī = k (104 - 96) = 2, so the blend is (T_g + 2) / 2.
  const CellFastThresholds faint = policy.for_cell(grey, {60, 60});
  const double faint_blend = 0.5 * t_g + 0.5 * adaptive.local_scale * 8.0;
  EXPECT_EQ(faint.initial, std::clamp(static_cast<int>(std::lround(faint_blend)),
                                      adaptive.min_threshold, adaptive.max_threshold));
  // Strong side: k (200 - 0) = 50 -> larger threshold than on the faint side.
  const CellFastThresholds strong = policy.for_cell(grey, {180, 60});
  EXPECT_GT(strong.initial, faint.initial);
  EXPECT_LE(strong.initial, adaptive.max_threshold);
  EXPECT_GE(faint.fallback, adaptive.min_fallback_threshold);
  EXPECT_LE(faint.fallback, faint.initial);
  EXPECT_EQ(strong.fallback, static_cast<int>(std::lround(strong.initial * 7.0 / 20.0)));
}

TEST(FastThresholdMode, RoundTripsThroughItsName) {
  for (const FastThresholdMode mode : {FastThresholdMode::fixed, FastThresholdMode::adaptive}) {
    EXPECT_EQ(fast_threshold_mode_from_string(to_string(mode)), mode);
  }
  EXPECT_FALSE(fast_threshold_mode_from_string("Adaptive").has_value());
}

}  // namespace
}  // namespace stillslam
