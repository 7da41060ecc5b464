#include <gtest/gtest.h>

#include "stillslam/semantics/detection.hpp"
#include "stillslam/semantics/image_transform.hpp"

namespace stillslam {
namespace {

void expect_round_trip(const ImageTransform& transform) {
  const cv::Rect2f box(100.0f, 50.0f, 200.0f, 120.0f);
  const cv::Rect2f back = transform.to_image(transform.to_input(box));
  EXPECT_NEAR(back.x, box.x, 1e-3f);
  EXPECT_NEAR(back.y, box.y, 1e-3f);
  EXPECT_NEAR(back.width, box.width, 1e-3f);
  EXPECT_NEAR(back.height, box.height, 1e-3f);
}

TEST(ImageTransform, TopLeftLetterboxKeepsAspectWithoutOffset) {
  const auto t = make_image_transform(ResizeMode::letterbox_top_left, {640, 480}, {416, 416});
  EXPECT_FLOAT_EQ(t.scale_x, 0.65f);
  EXPECT_FLOAT_EQ(t.scale_y, 0.65f);
  EXPECT_EQ(t.content_rect(), cv::Rect(0, 0, 416, 312));
  expect_round_trip(t);
}

TEST(ImageTransform, CentredLetterboxSplitsThePadding) {
  const auto t = make_image_transform(ResizeMode::letterbox_centered, {810, 1080}, {640, 640});
  // scale 640/1080: content 480 x 640, 80 px each side.
  EXPECT_EQ(t.content_rect(), cv::Rect(80, 0, 480, 640));
  EXPECT_FLOAT_EQ(t.offset_x, 80.0f);
  expect_round_trip(t);
}

TEST(ImageTransform, TrimmedLetterboxKeepsTheNativeScaleAndPadsOnlyToTheStride) {
  EXPECT_EQ(trimmed_letterbox_size({640, 480}, {416, 416}), cv::Size(416, 320));   // 416 x 312
  EXPECT_EQ(trimmed_letterbox_size({810, 1080}, {416, 416}), cv::Size(320, 416));  // 312 x 416
  EXPECT_EQ(trimmed_letterbox_size({1280, 720}, {640, 640}), cv::Size(640, 384));  // 640 x 360
  EXPECT_EQ(trimmed_letterbox_size({500, 500}, {416, 416}), cv::Size(416, 416));
  EXPECT_EQ(trimmed_letterbox_size({640, 384}, {640, 640}), cv::Size(640, 384));  // exact
  // The trimmed input scales the image as the native letterbox does.
  const ImageTransform native =
      make_image_transform(ResizeMode::letterbox_top_left, {640, 480}, {416, 416});
  const ImageTransform trimmed = make_image_transform(
      ResizeMode::letterbox_top_left, {640, 480}, trimmed_letterbox_size({640, 480}, {416, 416}));
  EXPECT_FLOAT_EQ(trimmed.scale_x, native.scale_x);
  EXPECT_FLOAT_EQ(trimmed.scale_y, native.scale_y);
}

TEST(ImageTransform, StretchScalesEachAxis) {
  const auto t = make_image_transform(ResizeMode::stretch, {640, 480}, {320, 320});
  EXPECT_FLOAT_EQ(t.scale_x, 0.5f);
  EXPECT_FLOAT_EQ(t.scale_y, 320.0f / 480.0f);
  EXPECT_EQ(t.content_rect(), cv::Rect(0, 0, 320, 320));
  expect_round_trip(t);
}

TEST(ImageTransform, BlobHoldsTheResizedImageAndPadValue) {
  cv::Mat image(240, 320, CV_8UC3, cv::Scalar(10, 20, 30));  // B, G, R
  const auto t = make_image_transform(ResizeMode::letterbox_centered, image.size(), {64, 64});
  const InputFormat format{ResizeMode::letterbox_centered, ResizeInterpolation::linear, true,
                           1.0 / 255.0, 114.0};
  const cv::Mat blob = make_input_blob(image, t, format);
  ASSERT_EQ(blob.dims, 4);
  EXPECT_EQ(blob.size[1], 3);
  EXPECT_EQ(blob.size[2], 64);
  // Content rows 8..55 (48 px high); row 0 is padding. swap_rb puts R first.
  EXPECT_NEAR(blob.ptr<float>(0, 0, 0)[10], 114.0f / 255.0f, 1e-6f);
  EXPECT_NEAR(blob.ptr<float>(0, 0, 30)[10], 30.0f / 255.0f, 1e-6f);
  EXPECT_NEAR(blob.ptr<float>(0, 2, 30)[10], 10.0f / 255.0f, 1e-6f);
}

}  // namespace
}  // namespace stillslam
