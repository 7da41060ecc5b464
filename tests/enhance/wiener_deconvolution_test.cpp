// Wiener deconvolution with the right kernel brings a motion-blurred image back towards the
// sharp one, also with noise on the blurred image.
#include "stillslam/enhance/wiener_deconvolution.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "enhance/test_images.hpp"
#include "stillslam/enhance/motion_blur_kernel.hpp"

namespace stillslam {
namespace {

cv::Mat grey_float(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Mat values;
  grey.convertTo(values, CV_32F);
  return values;
}

cv::Mat to_8u(const cv::Mat& values) {
  cv::Mat image;
  values.convertTo(image, CV_8U);
  return image;
}

TEST(WienerDeconvolution, RestoresAMotionBlurredImage) {
  const PinholeCamera camera(500.0, 500.0, 160.0, 120.0, 320, 240);
  Vector6d velocity;
  velocity << 0.0, 0.0, 0.0, 0.2, 0.8, 0.0;  // a pan and a tilt: 8 x 2 px over 20 ms
  const auto kernel = motion_blur_kernel(camera, {160.0, 120.0}, 2.0, velocity, 0.02, 32, 50.0);
  ASSERT_GT(kernel.length_px, 7.0);
  const cv::Mat sharp = grey_float(test::textured_image(320, 240, 11));
  const cv::Mat blurred = apply_psf(sharp, kernel.psf);
  cv::Mat noisy = blurred.clone();
  cv::Mat noise(noisy.size(), CV_32F);
  cv::randn(noise, 0.0, 1.0);  // about the noise of an 8-bit camera
  noisy += noise;
  const cv::Rect inside(24, 24, 272, 192);
  const double before = test::psnr_inside(to_8u(noisy), to_8u(sharp), inside);
  const double after =
      test::psnr_inside(to_8u(wiener_deconvolve(noisy, kernel.psf, 0.01)), to_8u(sharp), inside);
  EXPECT_GT(after, before + 4.0) << "PSNR blurred " << before << " dB, deconvolved " << after;
}

TEST(WienerDeconvolution, TheIdentityKernelChangesNothing) {
  const cv::Mat image = grey_float(test::textured_image(100, 80, 12));
  const cv::Mat identity = cv::Mat::ones(1, 1, CV_32F);
  const cv::Mat result = wiener_deconvolve(image, identity, 1e-6);
  EXPECT_LT(cv::norm(result, image, cv::NORM_INF), 0.05);
}

TEST(WienerDeconvolution, RejectsWrongTypesAndEvenKernels) {
  const cv::Mat image(50, 50, CV_32F, cv::Scalar(1));
  EXPECT_THROW((void)wiener_deconvolve(cv::Mat(50, 50, CV_8U), cv::Mat::ones(3, 3, CV_32F), 0.01),
               std::invalid_argument);
  EXPECT_THROW((void)wiener_deconvolve(image, cv::Mat::ones(2, 3, CV_32F), 0.01),
               std::invalid_argument);
}

}  // namespace
}  // namespace stillslam
