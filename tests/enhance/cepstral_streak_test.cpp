// The cepstral streak (enhance/cepstral_streak): the straight blur a tile shows is found from a
// prediction that is off in both length and angle, and only a blurred tile shows a dip. Also the
// straight kernels it produces (enhance/motion_blur_kernel).
#include "stillslam/enhance/cepstral_streak.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "enhance/test_images.hpp"
#include "stillslam/enhance/motion_blur_kernel.hpp"

namespace stillslam {
namespace {

Eigen::Vector2d turned(const Eigen::Vector2d& extent, double degrees, double scale) {
  const double angle = degrees * std::numbers::pi / 180.0;
  return scale * Eigen::Vector2d(std::cos(angle) * extent.x() - std::sin(angle) * extent.y(),
                                 std::sin(angle) * extent.x() + std::cos(angle) * extent.y());
}

// The angle between two streaks' lines, degrees in [0, 90].
double line_angle_deg(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double cosine = std::abs(a.normalized().dot(b.normalized()));
  return std::acos(std::min(cosine, 1.0)) * 180.0 / std::numbers::pi;
}

cv::Mat luminance_tile(const cv::Mat& image) {
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  cv::Mat tile;
  grey(cv::Rect(80, 40, 160, 160)).convertTo(tile, CV_32F);
  return tile;
}

TEST(CepstralStreak, FindsTheRenderedBlurFromAPredictionOffInLengthAndAngle) {
  const cv::Mat sharp = test::textured_image(320, 240, 7);
  for (const Eigen::Vector2d& truth : {Eigen::Vector2d(10.0, 0.0), Eigen::Vector2d(6.0, 6.0),
                                       Eigen::Vector2d(-3.0, 12.0), Eigen::Vector2d(15.0, -5.0)}) {
    const cv::Mat tile =
        luminance_tile(test::blur_by_translation(sharp, cv::Point2d(truth.x(), truth.y())));
    for (const auto& [degrees, scale] : {std::pair{20.0, 0.7}, std::pair{-15.0, 1.5}}) {
      const auto streak = find_cepstral_streak(tile, turned(truth, degrees, scale), {});
      ASSERT_TRUE(streak.has_value()) << truth.transpose() << " from " << degrees << " deg";
      EXPECT_NEAR(streak->extent.norm(), truth.norm(), 0.75) << truth.transpose();
      EXPECT_LE(line_angle_deg(streak->extent, truth), 5.0) << truth.transpose();
    }
  }
}

TEST(CepstralStreak, TheDipStandsOutOnlyOnABlurredTile) {
  // The deepest dip anywhere in the searched annulus, significant or not.
  StreakSearchSettings any_dip;
  any_dip.min_dip_sigmas = -1e9;
  for (const unsigned seed : {1U, 2U, 3U, 4U}) {
    const cv::Mat image = test::textured_image(320, 240, seed);
    const Eigen::Vector2d predicted(8.0, 3.0);
    const auto sharp = find_cepstral_streak(luminance_tile(image), predicted, any_dip);
    const auto blurred = find_cepstral_streak(
        luminance_tile(test::blur_by_translation(image, {9.0, 4.0})), predicted, any_dip);
    ASSERT_TRUE(sharp && blurred);
    EXPECT_LT(sharp->dip_sigmas, StreakSearchSettings{}.min_dip_sigmas) << "seed " << seed;
    EXPECT_GT(blurred->dip_sigmas, 3.0 * StreakSearchSettings{}.min_dip_sigmas) << "seed " << seed;
  }
}

TEST(CepstralStreak, APredictionTooShortToSearchGivesNothing) {
  const cv::Mat tile =
      luminance_tile(test::blur_by_translation(test::textured_image(320, 240, 7), {10.0, 0.0}));
  EXPECT_FALSE(find_cepstral_streak(tile, {1.0, 0.0}, {}).has_value());
}

TEST(LinearMotionBlurKernel, IsAStraightStreakWhoseExtentReadsBack) {
  for (const Eigen::Vector2d& extent : {Eigen::Vector2d(9.0, 0.0), Eigen::Vector2d(5.0, -7.0)}) {
    const MotionBlurKernel kernel = linear_motion_blur_kernel(extent);
    EXPECT_NEAR(kernel.length_px, extent.norm(), 1e-9);
    EXPECT_NEAR(cv::sum(kernel.psf)[0], 1.0, 1e-5);
    const Eigen::Vector2d read = kernel_extent(kernel);
    EXPECT_NEAR(read.norm(), extent.norm(), 1e-9);
    EXPECT_LE(line_angle_deg(read, extent), 0.5);
  }
  // Convolving with it is the rendered translation blur, away from the borders.
  const cv::Mat sharp = test::textured_image(320, 240, 3);
  const cv::Mat rendered = test::blur_by_translation(sharp, {9.0, 4.0});
  const cv::Mat convolved = apply_psf(sharp, linear_motion_blur_kernel({9.0, 4.0}).psf);
  EXPECT_GT(test::psnr_inside(convolved, rendered, cv::Rect(20, 20, 280, 200)), 40.0);
}

}  // namespace
}  // namespace stillslam
