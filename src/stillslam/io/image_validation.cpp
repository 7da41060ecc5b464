#include "stillslam/io/image_validation.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <system_error>
#include <vector>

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

std::vector<unsigned char> read_bytes(const std::filesystem::path& file) {
  // One read of the whole file: this runs for every image of a run (the prefetch thread).
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) {
    throw ImageError(file, "cannot be opened for reading");
  }
  std::vector<unsigned char> bytes(static_cast<std::size_t>(in.tellg()));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()))) {
    throw ImageError(file, "read error");
  }
  return bytes;
}

bool starts_with(const std::vector<unsigned char>& bytes,
                 std::initializer_list<unsigned char> head) {
  return bytes.size() >= head.size() && std::equal(head.begin(), head.end(), bytes.begin());
}

// The decoders hand back what they read of a file cut short (libjpeg fills the missing rows
// grey and only warns), so a truncated JPEG or PNG is recognised by its missing end marker: a
// JPEG ends with EOI (FF D9; some writers pad with zero bytes after it), a PNG with its IEND
// chunk. Inside JPEG data FF D9 cannot occur otherwise (0xFF is stuffed as FF 00).
void check_complete(const std::filesystem::path& file, const std::vector<unsigned char>& bytes) {
  if (starts_with(bytes, {0xFF, 0xD8})) {
    std::size_t end = bytes.size();
    while (end > 2 && bytes[end - 1] == 0x00) {
      --end;
    }
    if (end < 4 || bytes[end - 2] != 0xFF || bytes[end - 1] != 0xD9) {
      throw ImageError(file, fmt::format("truncated JPEG: the {} bytes end without the "
                                         "end-of-image marker",
                                         bytes.size()));
    }
  } else if (starts_with(bytes, {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'})) {
    constexpr std::array<unsigned char, 4> kIend{'I', 'E', 'N', 'D'};
    if (bytes.size() < 8 + 12 || !std::equal(kIend.begin(), kIend.end(), bytes.end() - 8)) {
      throw ImageError(file, fmt::format("truncated PNG: the {} bytes end without the IEND "
                                         "chunk",
                                         bytes.size()));
    }
  }
}

cv::Mat decode(const std::filesystem::path& file, int width, int height) {
  std::error_code refused;  // a listed name too long for the system does not exist either
  if (!std::filesystem::exists(file, refused)) {
    throw ImageError(file, "image file does not exist");
  }
  const std::vector<unsigned char> bytes = read_bytes(file);
  if (bytes.empty()) {
    throw ImageError(file, "image file is empty (0 bytes)");
  }
  check_complete(file, bytes);
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw ImageError(file, "cannot be decoded as an image: " + std::string(e.what()));
  }
  if (image.empty()) {
    throw ImageError(file, "cannot be decoded as an image (corrupt or not an image format)");
  }
  if (image.cols != width || image.rows != height) {
    throw ImageError(file,
                     fmt::format("image is {}x{}, expected {}x{} (the camera's width x height)",
                                 image.cols, image.rows, width, height));
  }
  return image;
}

}  // namespace

std::string image_type_name(const cv::Mat& image) {
  return fmt::format("{} {}-channel", depth_name(image.depth()), image.channels());
}

namespace {

// Why `image` cannot be a colour image, or nothing when it can.
std::optional<std::string> colour_problem(const cv::Mat& image) {
  if (image.depth() != CV_8U) {
    return "colour image must be 8-bit, got " + image_type_name(image);
  }
  if (image.channels() != 1 && image.channels() != 3 && image.channels() != 4) {
    return "colour image must have 1, 3 or 4 channels, got " + image_type_name(image);
  }
  return std::nullopt;
}

ColourImages convert_colour(const cv::Mat& image, bool colour_order_rgb) {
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
    default:  // 1 channel (colour_problem() allows nothing else)
      out.grey = image;
      cv::cvtColor(image, out.bgr, cv::COLOR_GRAY2BGR);
      break;
  }
  return out;
}

}  // namespace

ColourImages read_colour_image(const std::filesystem::path& file, int width, int height,
                               bool colour_order_rgb) {
  const cv::Mat image = decode(file, width, height);
  if (const auto problem = colour_problem(image)) {
    throw ImageError(file, *problem);
  }
  return convert_colour(image, colour_order_rgb);
}

ColourImages colour_images_from(const cv::Mat& image, bool colour_order_rgb,
                                const std::string& source) {
  if (const auto problem = colour_problem(image)) {
    throw Error(source + ": " + *problem);
  }
  return convert_colour(image, colour_order_rgb);
}

cv::Mat read_depth_image(const std::filesystem::path& file, int width, int height,
                         double depth_map_factor) {
  const cv::Mat raw = decode(file, width, height);
  if (raw.type() != CV_16UC1) {
    throw ImageError(file, "depth image must be 16-bit single-channel (TUM format PNG), got " +
                               image_type_name(raw));
  }
  cv::Mat metres = depth_metres_from_raw(raw, depth_map_factor);
  if (cv::countNonZero(metres) == 0) {
    throw ImageError(file, "empty depth: no pixel has a depth reading (all 0 or 65535)");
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
    throw ImageError(file,
                     "image must be 8-bit grey (single channel), got " + image_type_name(image));
  }
  return image;
}

}  // namespace stillslam
