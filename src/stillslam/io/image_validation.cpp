#include "stillslam/io/image_validation.hpp"

#include <cstdint>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

constexpr std::uint16_t kInvalidDepth = 65535;

std::string depth_name(int depth) {
  switch (depth) {
    case CV_8U:
      return "8-bit unsigned";
    case CV_8S:
      return "8-bit signed";
    case CV_16U:
      return "16-bit unsigned";
    case CV_16S:
      return "16-bit signed";
    case CV_32S:
      return "32-bit integer";
    case CV_32F:
      return "32-bit float";
    case CV_64F:
      return "64-bit float";
    default:
      return "unknown-depth";
  }
}

cv::Mat decode(const std::filesystem::path& file, int width, int height) {
  if (!std::filesystem::exists(file)) {
    throw Error(file, "image file does not exist");
  }
  cv::Mat image;
  try {
    image = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw Error(file, "cannot be decoded as an image: " + std::string(e.what()));
  }
  if (image.empty()) {
    throw Error(file, "cannot be decoded as an image (empty, truncated or not an image format)");
  }
  if (image.cols != width || image.rows != height) {
    throw Error(file, fmt::format("image is {}x{}, expected {}x{} (the camera's width x height)",
                                  image.cols, image.rows, width, height));
  }
  return image;
}

}  // namespace

std::string image_type_name(const cv::Mat& image) {
  return fmt::format("{} {}-channel", depth_name(image.depth()), image.channels());
}

ColourImages read_colour_image(const std::filesystem::path& file, int width, int height,
                               bool colour_order_rgb) {
  return colour_images_from(decode(file, width, height), colour_order_rgb, file.string());
}

ColourImages colour_images_from(const cv::Mat& image, bool colour_order_rgb,
                                const std::string& source) {
  if (image.depth() != CV_8U) {
    throw Error(source + ": colour image must be 8-bit, got " + image_type_name(image));
  }
  ColourImages out;
  switch (image.channels()) {
    case 3:
      out.bgr = image;
      cv::cvtColor(image, out.grey, colour_order_rgb ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
      break;
    case 4:
      cv::cvtColor(image, out.bgr, cv::COLOR_BGRA2BGR);
      cv::cvtColor(image, out.grey, colour_order_rgb ? cv::COLOR_RGBA2GRAY : cv::COLOR_BGRA2GRAY);
      break;
    case 1:
      out.grey = image;
      cv::cvtColor(image, out.bgr, cv::COLOR_GRAY2BGR);
      break;
    default:
      throw Error(source + ": colour image must have 1, 3 or 4 channels, got " +
                  image_type_name(image));
  }
  return out;
}

cv::Mat read_depth_image(const std::filesystem::path& file, int width, int height,
                         double depth_map_factor) {
  const cv::Mat raw = decode(file, width, height);
  if (raw.type() != CV_16UC1) {
    throw Error(file, "depth image must be 16-bit single-channel (TUM format PNG), got " +
                          image_type_name(raw));
  }
  cv::Mat metres = depth_metres_from_raw(raw, depth_map_factor);
  if (cv::countNonZero(metres) == 0) {
    throw Error(file, "empty depth: no pixel has a depth reading (all 0 or 65535)");
  }
  return metres;
}

cv::Mat depth_metres_from_raw(const cv::Mat& raw, double depth_map_factor) {
  cv::Mat metres;
  raw.convertTo(metres, CV_32F, 1.0 / depth_map_factor);
  metres.setTo(0.0f, raw == kInvalidDepth);
  return metres;
}

cv::Mat read_grey_image(const std::filesystem::path& file, int width, int height) {
  const cv::Mat image = decode(file, width, height);
  if (image.type() != CV_8UC1) {
    throw Error(file, "image must be 8-bit grey (single channel), got " + image_type_name(image));
  }
  return image;
}

}  // namespace stillslam
