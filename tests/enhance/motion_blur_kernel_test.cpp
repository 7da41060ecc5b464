// Kernels from a known camera motion: the right length and direction for a pan and a
// rotation, and a PSF whose convolution reproduces the blur rendered by averaging the moving
// image.
#include "stillslam/enhance/motion_blur_kernel.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "enhance/test_images.hpp"

namespace stillslam {
namespace {

const PinholeCamera kCamera(500.0, 500.0, 160.0, 120.0, 320, 240);

TEST(MotionBlurKernel, APanAlongXBlursAlongRowsByFocalTimesSpeedOverDepth) {
  // The camera moves 0.5 m/s to the left (points move +x in its frame) for 20 ms, 2 m away:
  // 500 px * 0.5 m/s * 0.02 s / 2 m = 2.5 px.
  const auto kernel =
      motion_blur_kernel(kCamera, {160.0, 120.0}, 2.0,
                         test::twist({0.5, 0.0, 0.0}, Eigen::Vector3d::Zero()), 0.02, 32, 100.0);
  EXPECT_NEAR(kernel.length_px, 2.5, 0.05);
  EXPECT_NEAR(cv::sum(kernel.psf)[0], 1.0, 1e-5);
  const int centre = kernel.psf.rows / 2;
  // All of the weight on the centre row.
  EXPECT_NEAR(cv::sum(kernel.psf.row(centre))[0], 1.0, 1e-5);
}

TEST(MotionBlurKernel, ARotationBlursByFocalTimesAngle) {
  // 1 rad/s about the camera's y axis for 20 ms: 500 px * 0.02 rad = 10 px at the centre,
  // whatever the depth.
  for (const double depth : {0.5, 5.0}) {
    const auto kernel =
        motion_blur_kernel(kCamera, {160.0, 120.0}, depth,
                           test::twist(Eigen::Vector3d::Zero(), {0.0, 1.0, 0.0}), 0.02, 32, 100.0);
    EXPECT_NEAR(kernel.length_px, 10.0, 0.1) << depth;
  }
}

TEST(MotionBlurKernel, LongPathsAreClippedAboutTheirMiddle) {
  const auto kernel =
      motion_blur_kernel(kCamera, {160.0, 120.0}, 1.0,
                         test::twist({2.0, 0.0, 0.0}, Eigen::Vector3d::Zero()), 0.03, 32, 15.0);
  EXPECT_NEAR(kernel.length_px, 15.0, 0.2);
  EXPECT_LE(kernel.psf.cols, 15 + 5);
}

TEST(MotionBlurKernel, NoMotionIsTheIdentity) {
  const auto kernel =
      motion_blur_kernel(kCamera, {100.0, 50.0}, 2.0, Vector6d::Zero(), 0.02, 32, 100.0);
  EXPECT_NEAR(kernel.length_px, 0.0, 1e-9);
  const int centre = kernel.psf.rows / 2;
  EXPECT_NEAR(kernel.psf.at<float>(centre, centre), 1.0F, 1e-5F);
}

TEST(MotionBlurKernel, ItsConvolutionMatchesTheBlurOfTheMovingImage) {
  const cv::Mat sharp = test::textured_image(320, 240, 5);
  // A diagonal pan of (9, -4) px over the exposure: speed (9, -4) px * depth / (f * exposure).
  const double depth = 2.0;
  const double exposure = 0.02;
  const Eigen::Vector3d velocity(9.0 * depth / (500.0 * exposure),
                                 -4.0 * depth / (500.0 * exposure), 0.0);
  const auto kernel =
      motion_blur_kernel(kCamera, {160.0, 120.0}, depth,
                         test::twist(velocity, Eigen::Vector3d::Zero()), exposure, 32, 100.0);
  EXPECT_NEAR(kernel.length_px, std::hypot(9.0, 4.0), 0.1);
  const cv::Mat rendered = test::blur_by_translation(sharp, {9.0, -4.0}, 128);
  const cv::Mat predicted = apply_psf(sharp, kernel.psf);
  const cv::Rect inside(20, 20, 280, 200);
  EXPECT_GT(test::psnr_inside(predicted, rendered, inside), 38.0);
  // The kernel turned the other way round is a different blur.
  cv::Mat turned;
  cv::flip(kernel.psf, turned, 1);
  EXPECT_LT(test::psnr_inside(apply_psf(sharp, turned), rendered, inside), 30.0);
}

}  // namespace
}  // namespace stillslam
