// The deblurring stage: a sharp frame or a still camera is passed through untouched (the same
// pixels, no copy), a blurred frame under a known motion comes out closer to the sharp one,
// and each tile uses its own depth.
#include "stillslam/enhance/motion_deblur.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "enhance/test_images.hpp"
#include "stillslam/enhance/motion_blur_kernel.hpp"

namespace stillslam {
namespace {

// PSNR of the luminance: what features and the detector see (the stage deblurs luminance only).
double luminance_psnr(const cv::Mat& image, const cv::Mat& reference, const cv::Rect& inside) {
  cv::Mat a;
  cv::Mat b;
  cv::cvtColor(image, a, cv::COLOR_BGR2GRAY);
  cv::cvtColor(reference, b, cv::COLOR_BGR2GRAY);
  return test::psnr_inside(a, b, inside);
}

const PinholeCamera kDeblurCamera(500.0, 500.0, 160.0, 120.0, 320, 240);

Vector6d pan(double metres_per_second) {
  Vector6d xi = Vector6d::Zero();
  xi(0) = metres_per_second;
  return xi;
}

DeblurSettings settings() {
  DeblurSettings s;
  s.enabled = true;
  s.tiles_x = 2;
  s.tiles_y = 2;
  return s;
}

TEST(MotionDeblurrer, LeavesSharpFramesAndStillCamerasAlone) {
  MotionDeblurrer deblurrer(kDeblurCamera, settings());
  const cv::Mat sharp = test::textured_image(320, 240, 21);
  const cv::Mat depth(240, 320, CV_32F, cv::Scalar(2.0F));
  const auto outcome = deblurrer.enhance(sharp, depth, pan(1.0));
  EXPECT_FALSE(outcome.enhanced);
  EXPECT_EQ(outcome.image.data, sharp.data);  // not even copied
  EXPECT_LT(outcome.blur.value(), settings().blur_threshold);

  const cv::Mat blurred = test::blur_by_translation(sharp, {12.0, 0.0});
  EXPECT_FALSE(deblurrer.enhance(blurred, depth, std::nullopt).enhanced);      // no motion known
  EXPECT_FALSE(deblurrer.enhance(blurred, depth, Vector6d::Zero()).enhanced);  // standing still
}

TEST(MotionDeblurrer, BringsABlurredFrameCloserToTheSharpOne) {
  MotionDeblurrer deblurrer(kDeblurCamera, settings());
  const cv::Mat sharp = test::textured_image(320, 240, 22);
  // 1.2 m/s, 2 m away, 20 ms: 6 px.
  const cv::Mat depth(240, 320, CV_32F, cv::Scalar(2.0F));
  const cv::Mat blurred = test::blur_by_translation(sharp, {6.0, 0.0});
  const cv::Mat input = blurred.clone();
  const auto outcome = deblurrer.enhance(blurred, depth, pan(1.2));
  ASSERT_TRUE(outcome.enhanced);
  EXPECT_EQ(cv::norm(blurred, input, cv::NORM_INF), 0.0);  // the input is left as it was
  EXPECT_NEAR(outcome.longest_kernel_px, 6.0, 0.1);
  const cv::Rect inside(20, 20, 280, 200);
  const double before = luminance_psnr(blurred, sharp, inside);
  const double after = luminance_psnr(outcome.image, sharp, inside);
  EXPECT_GT(after, before + 3.0) << "PSNR blurred " << before << " dB, deblurred " << after;
}

TEST(MotionDeblurrer, RefinedKernelsFollowTheImageWhereThePredictionIsWrong) {
  // The image moves 10 px along x over the exposure, 2 m away; the prediction turns the
  // camera the wrong way and too slowly (a streak of about 6 px at 40 degrees to the true one).
  const cv::Mat sharp = test::textured_image(320, 240, 24);
  const cv::Mat depth(240, 320, CV_32F, cv::Scalar(2.0F));
  const cv::Mat blurred = test::blur_by_translation(sharp, {10.0, 0.0});
  Vector6d predicted = Vector6d::Zero();
  predicted(3) = -0.4;  // about x: the image moves along y
  predicted(4) = -0.45;
  DeblurSettings refining = settings();
  refining.refine_kernel = true;
  const auto as_predicted =
      MotionDeblurrer(kDeblurCamera, settings()).enhance(blurred, depth, predicted);
  const auto refined = MotionDeblurrer(kDeblurCamera, refining).enhance(blurred, depth, predicted);
  ASSERT_TRUE(as_predicted.enhanced);
  ASSERT_TRUE(refined.enhanced);
  EXPECT_NEAR(refined.longest_kernel_px, 10.0, 1.0);
  const cv::Rect inside(20, 20, 280, 200);
  const double before = luminance_psnr(blurred, sharp, inside);
  EXPECT_LT(luminance_psnr(as_predicted.image, sharp, inside), before);  // the wrong kernel hurts
  EXPECT_GT(luminance_psnr(refined.image, sharp, inside), before + 3.0);
  // A sharp frame shows no streak, so nothing refits the velocity and it is left alone, even
  // past the blur threshold.
  refining.blur_threshold = 0.0;
  const auto untouched = MotionDeblurrer(kDeblurCamera, refining).enhance(sharp, depth, predicted);
  EXPECT_FALSE(untouched.enhanced);
  EXPECT_EQ(untouched.image.data, sharp.data);
}

TEST(MotionDeblurrer, EachTileTakesItsOwnDepth) {
  // Near on the left (1 m: 12 px of blur), far on the right (4 m: 3 px).
  const cv::Mat sharp = test::textured_image(320, 240, 23);
  cv::Mat depth(240, 320, CV_32F, cv::Scalar(4.0F));
  depth(cv::Rect(0, 0, 160, 240)).setTo(1.0F);
  const cv::Mat near_blur = test::blur_by_translation(sharp, {12.0, 0.0});
  const cv::Mat far_blur = test::blur_by_translation(sharp, {3.0, 0.0});
  cv::Mat blurred = far_blur.clone();
  near_blur(cv::Rect(0, 0, 160, 240)).copyTo(blurred(cv::Rect(0, 0, 160, 240)));
  MotionDeblurrer deblurrer(kDeblurCamera, settings());
  const auto outcome = deblurrer.enhance(blurred, depth, pan(1.2));
  ASSERT_TRUE(outcome.enhanced);
  EXPECT_NEAR(outcome.longest_kernel_px, 12.0, 0.2);
  // Away from the seam between the depths (tiles blend over 30 px either side of it).
  for (const cv::Rect inside : {cv::Rect(20, 20, 100, 200), cv::Rect(200, 20, 100, 200)}) {
    EXPECT_GT(luminance_psnr(outcome.image, sharp, inside),
              luminance_psnr(blurred, sharp, inside) + 2.0)
        << "tile at x " << inside.x;
  }
}

TEST(MotionDeblurrer, RejectsImagesAndDepthsOfTheWrongKind) {
  MotionDeblurrer deblurrer(kDeblurCamera, settings());
  EXPECT_THROW((void)deblurrer.enhance(cv::Mat(240, 320, CV_16U), cv::Mat(), pan(1.0)),
               std::invalid_argument);
  EXPECT_THROW(
      (void)deblurrer.enhance(cv::Mat(240, 320, CV_8UC3), cv::Mat(240, 320, CV_16U), pan(1.0)),
      std::invalid_argument);
}

}  // namespace
}  // namespace stillslam
