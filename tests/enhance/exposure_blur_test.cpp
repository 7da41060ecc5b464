// Rendered exposure blur: a camera panning in front of a flat textured wall gives the blur of
// the image translated across the exposure (the physical average), and a still camera none.
#include "stillslam/enhance/exposure_blur.hpp"

#include <gtest/gtest.h>

#include "enhance/test_images.hpp"

namespace stillslam {
namespace {

const PinholeCamera kPanCamera(500.0, 500.0, 80.0, 60.0, 160, 120);

// The camera's poses across the exposure while it moves `metres` along x (centred on the
// frame), as transforms from the frame's camera.
std::vector<SE3> pan(double metres, int samples) {
  std::vector<SE3> sample_from_frame;
  for (int k = 0; k < samples; ++k) {
    const double x = ((k + 0.5) / samples - 0.5) * metres;
    sample_from_frame.push_back(SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-x, 0, 0)));
  }
  return sample_from_frame;
}

TEST(ExposureBlur, APanPastAWallBlursAsTheTranslatedImageDoes) {
  const cv::Mat sharp = test::textured_image(160, 120, 11);
  const cv::Mat wall(sharp.size(), CV_32F, cv::Scalar(2.0));
  // 2 cm at 2 m with f = 500: 5 px of blur.
  const cv::Mat rendered = render_exposure_blur(sharp, wall, kPanCamera, pan(0.02, 32));
  const cv::Mat expected = test::blur_by_translation(sharp, {5.0, 0.0}, 32);
  const cv::Rect inside(10, 10, 140, 100);
  EXPECT_GT(test::psnr_inside(rendered, expected, inside), 40.0);
  EXPECT_LT(test::psnr_inside(rendered, sharp, inside), 30.0);  // it is blurred
}

TEST(ExposureBlur, ThePixelsWithoutDepthTakeTheMedianDepth) {
  const cv::Mat sharp = test::textured_image(160, 120, 12);
  cv::Mat wall(sharp.size(), CV_32F, cv::Scalar(2.0));
  wall(cv::Rect(0, 0, 80, 120)).setTo(0.0);  // half the wall unmeasured
  const cv::Mat rendered = render_exposure_blur(sharp, wall, kPanCamera, pan(0.02, 32));
  const cv::Mat expected = test::blur_by_translation(sharp, {5.0, 0.0}, 32);
  EXPECT_GT(test::psnr_inside(rendered, expected, cv::Rect(10, 10, 140, 100)), 40.0);
}

TEST(ExposureBlur, AStillCameraChangesNothing) {
  const cv::Mat sharp = test::textured_image(160, 120, 13);
  const cv::Mat wall(sharp.size(), CV_32F, cv::Scalar(1.5));
  const cv::Mat rendered = render_exposure_blur(sharp, wall, kPanCamera, pan(0.0, 8));
  EXPECT_LE(cv::norm(rendered, sharp, cv::NORM_INF), 1.0);
}

}  // namespace
}  // namespace stillslam
