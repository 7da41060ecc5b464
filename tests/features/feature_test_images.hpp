#pragma once
// Images shared by the features tests: a synthetic texture with corners everywhere, and real
// frames from ../shared/data read in place.
#include <filesystem>
#include <string>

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
