#pragma once
// Decoding and checking the image files of a sequence. Every failure is an ImageError naming
// the image file and what is wrong with it. A JPEG or PNG file that ends before its end marker
// (a truncated copy, a recording cut short) is an error too, although the decoders return the
// rows they got (libjpeg only warns).
#include <filesystem>
#include <string>
#include <utility>

#include <opencv2/core.hpp>

#include "stillslam/util/error.hpp"

namespace stillslam {

// An image file that cannot be used as a frame's image: missing, undecodable, truncated, of the
// wrong size or type. A run may skip the frame (its other frames are fine), so the file and the
// problem are kept apart as well as in the message.
class ImageError : public Error {
 public:
  ImageError(std::filesystem::path file, std::string problem)
      : Error(file, problem), file_(std::move(file)), problem_(std::move(problem)) {}

  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  [[nodiscard]] const std::string& problem() const { return problem_; }

 private:
  std::filesystem::path file_;
  std::string problem_;
};

struct ColourImages {
  cv::Mat bgr;   // CV_8UC3, channel order as cv::imread gives it
  cv::Mat grey;  // CV_8UC1, converted as ORB-SLAM converts
};

// An 8-bit colour image of exactly width x height. 3-channel files are the norm; 1-channel
// (grey) files are accepted and replicated to three channels, 4-channel files lose their alpha.
// The grey image is what ORB-SLAM2/3 compute from the same file: cv::imread gives the bytes in
// BGR order, and with Camera.RGB = 1 ORB-SLAM still applies RGB2GRAY to them (BGR2GRAY for
// Camera.RGB = 0). So for TUM-style settings (RGB = 1) the weights 0.299 / 0.114 of red and
// blue are swapped with respect to a "true" luminance; stillslam keeps this so its features see
// the same grey image as ORB-SLAM's.
ColourImages read_colour_image(const std::filesystem::path& file, int width, int height,
                               bool colour_order_rgb);

// The same conversion for an image already in memory (as cv::imread gives it, e.g. from a live
// camera): throws Error starting with `source` for anything but 8-bit 1, 3 or 4 channels. The
// colour image may share `image`'s pixels.
ColourImages colour_images_from(const cv::Mat& image, bool colour_order_rgb,
                                const std::string& source);

// Raw 16-bit depth (CV_16UC1) to CV_32FC1 metres, raw / depth_map_factor, with 0 and 65535
// (see below) as "no reading" (0).
cv::Mat depth_metres_from_raw(const cv::Mat& raw, double depth_map_factor);

// "16-bit unsigned 1-channel": an image's type in words, for error messages.
std::string image_type_name(const cv::Mat& image);

// A 16-bit single-channel depth PNG of exactly width x height, converted to CV_32FC1 metres as
// raw / depth_map_factor. 0 means "no reading"; 65535 (7-Scenes' invalid marker, and a saturated
// reading elsewhere) is mapped to 0 too. A depth image without any reading is an error ("empty
// depth"): it is a broken file, not a frame to track.
cv::Mat read_depth_image(const std::filesystem::path& file, int width, int height,
                         double depth_map_factor);

// An 8-bit single-channel image of exactly width x height (EuRoC's cameras are grey).
cv::Mat read_grey_image(const std::filesystem::path& file, int width, int height);

}  // namespace stillslam
