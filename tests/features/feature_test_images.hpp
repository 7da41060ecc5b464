#pragma once
// Images shared by the features tests: a synthetic texture with corners everywhere, and real
// frames from ../shared/data read in place.
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace stillslam::test {

// Blurred uniform noise: blobs of every orientation, so FAST fires all over the image.
inline cv::Mat textured_image(cv::Size size = {640, 480}, unsigned seed = 7) {
  cv::Mat noise(size, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat smooth;
  cv::GaussianBlur(noise, smooth, cv::Size(0, 0), 2.0);
  cv::Mat stretched;
  cv::normalize(smooth, stretched, 0, 255, cv::NORM_MINMAX);
  return stretched;
}

// The rectangles of rectangles_image(), before any shift.
inline std::vector<cv::Rect> drawn_rectangles() {
  return {cv::Rect(60, 60, 200, 140), cv::Rect(380, 80, 180, 120), cv::Rect(100, 290, 160, 130),
          cv::Rect(400, 280, 170, 150)};
}

// Dark background with bright filled rectangles, moved by `shift` pixels: every side is a
// straight step edge for the line detectors. A mild blur keeps LSD's gradients clean; the noise
// (fixed to the pixel grid, it does not move with the shift) keeps LBD's bands from being
// constant.
inline cv::Mat rectangles_image(cv::Point shift = {0, 0}) {
  cv::Mat image(480, 640, CV_8UC1, cv::Scalar(40));
  const int grey_levels[] = {200, 170, 220, 150};
  const std::vector<cv::Rect> rects = drawn_rectangles();
  for (std::size_t i = 0; i < rects.size(); ++i) {
    cv::rectangle(image, rects[i] + shift, cv::Scalar(grey_levels[i]), cv::FILLED);
  }
  cv::Mat noise(image.size(), CV_8UC1);
  cv::RNG rng(3);
  rng.fill(noise, cv::RNG::NORMAL, 0, 3);
  cv::add(image, noise, image);
  cv::GaussianBlur(image, image, cv::Size(3, 3), 0.8);
  return image;
}

inline cv::Mat read_grey(const std::filesystem::path& file) {
  cv::Mat grey = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (grey.empty()) {
    throw std::runtime_error("cannot read " + file.string());
  }
  return grey;
}

inline constexpr const char* kKitchenFrame0 =
    "data/7scenes_redkitchen_f000-599/rgb/frame-000000.color.jpg";

}  // namespace stillslam::test
