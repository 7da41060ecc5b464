// The blur effect measure: grows with the blur, does not care about contrast or brightness,
// and sees the direction of a motion blur.
#include "stillslam/enhance/blur_measure.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "enhance/test_images.hpp"

namespace stillslam {
namespace {

TEST(BlurMeasure, GrowsWithTheBlur) {
  const cv::Mat sharp = test::textured_image(320, 240, 1);
  double previous = measure_blur(sharp).value();
  EXPECT_LT(previous, 0.35);
  for (const int size : {3, 7, 11, 17}) {
    cv::Mat blurred;
    cv::GaussianBlur(sharp, blurred, cv::Size(size, size), 0);
    const double value = measure_blur(blurred).value();
    EXPECT_GT(value, previous) << "Gaussian " << size;
    previous = value;
  }
  EXPECT_GT(previous, 0.6);
}

TEST(BlurMeasure, DoesNotDependOnContrastOrBrightness) {
  const cv::Mat sharp = test::textured_image(320, 240, 2);
  cv::Mat dim;
  sharp.convertTo(dim, CV_8U, 0.5, 40);
  EXPECT_NEAR(measure_blur(dim).value(), measure_blur(sharp).value(), 0.02);
}

TEST(BlurMeasure, SeesTheDirectionOfAMotionBlur) {
  const cv::Mat sharp = test::textured_image(320, 240, 3);
  const auto pan = measure_blur(test::blur_by_translation(sharp, {12.0, 0.0}));
  EXPECT_GT(pan.horizontal, pan.vertical + 0.15);
  const auto tilt = measure_blur(test::blur_by_translation(sharp, {0.0, 12.0}));
  EXPECT_GT(tilt.vertical, tilt.horizontal + 0.15);
  EXPECT_NEAR(pan.value(), tilt.value(), 0.05);
}

TEST(BlurMeasure, AFlatImageIsAsBlurredAsCanBe) {
  EXPECT_DOUBLE_EQ(measure_blur(cv::Mat(100, 100, CV_8U, cv::Scalar(90))).value(), 1.0);
}

TEST(BlurMeasure, RejectsImagesItCannotMeasure) {
  EXPECT_THROW((void)measure_blur(cv::Mat(100, 100, CV_16U)), std::invalid_argument);
  EXPECT_THROW((void)measure_blur(cv::Mat(5, 100, CV_8U)), std::invalid_argument);
}

}  // namespace
}  // namespace stillslam
