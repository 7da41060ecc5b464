#pragma once
// RGB-D sequences in the TUM layout (rgb.txt, depth.txt, optional associations.txt,
// optional groundtruth.txt). 7-Scenes and Bonn use the same layout with another depth factor,
// which comes from the settings. The index is read up front; images are decoded lazily.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/geometry/stamped_pose.hpp"

namespace stillslam {

struct RgbdFrameRecord {
  std::size_t index = 0;
  double timestamp = 0.0;  // colour timestamp, the frame's time everywhere downstream
  double depth_timestamp = 0.0;
  std::filesystem::path colour_path;  // absolute
  std::filesystem::path depth_path;   // absolute
};

// What every decoded frame must satisfy; a violation is an Error naming the file.
struct RgbdImageExpectations {
  int width = 640;
  int height = 480;
  double depth_map_factor = 5000.0;  // raw / factor = metres
  bool colour_order_rgb = true;      // Camera.RGB; images are always returned as BGR
};

struct RgbdFrame {
  std::size_t index = 0;
  double timestamp = 0.0;
  cv::Mat colour;  // CV_8UC3, BGR
  cv::Mat grey;    // CV_8UC1
  cv::Mat depth;   // CV_32FC1, metres; 0 where the sensor has no reading; empty for stereo
  // CV_8UC1: the rectified right image of a stereo pair (then `grey` is the rectified left
  // one and `colour` the same as BGR); empty for RGB-D.
  cv::Mat right;
  std::filesystem::path colour_path;
  std::filesystem::path depth_path;  // the right image's file for a stereo pair
};

// A frame whose images cannot be used (ImageError): the run reports it and goes on.
struct BadFrame {
  std::size_t index = 0;
  double timestamp = 0.0;
  std::filesystem::path file;  // the image that is missing, truncated, of the wrong size, ...
  std::string problem;
};

using LoadedFrame = std::variant<RgbdFrame, BadFrame>;

[[nodiscard]] inline std::size_t index_of(const LoadedFrame& frame) {
  return std::visit([](const auto& either) { return either.index; }, frame);
}

// What a run does with a bad frame: skip it (reported, the run goes on) or fail (the frame's
// ImageError ends the run).
enum class BadFramePolicy { skip, fail };

class RgbdDataset {
 public:
  // Opens a TUM-layout folder. Uses associations.txt when present, otherwise associates rgb.txt
  // and depth.txt exactly like TUM's associate.py (offset 0, max_difference seconds).
  // Throws Error naming the file for a missing folder, missing lists, malformed lines,
  // unordered or duplicate timestamps, an empty result, and lists none of whose images exist
  // (a wrong folder). A single missing image is the bad frame of load().
  static RgbdDataset open_tum(const std::filesystem::path& root, double max_difference = 0.02);

  [[nodiscard]] const std::filesystem::path& root() const { return root_; }
  [[nodiscard]] std::size_t size() const { return records_.size(); }
  [[nodiscard]] const RgbdFrameRecord& record(std::size_t index) const {
    return records_.at(index);
  }
  [[nodiscard]] const std::vector<RgbdFrameRecord>& records() const { return records_; }
  // groundtruth.txt when the folder has one.
  [[nodiscard]] const std::optional<Trajectory>& ground_truth() const { return ground_truth_; }

  // Decodes and validates one frame. Throws Error naming the image file for a missing file,
  // undecodable data, wrong size or type, non-16-bit depth, or a depth image with no valid pixel.
  [[nodiscard]] RgbdFrame load(std::size_t index, const RgbdImageExpectations& expect) const;
  // load(), with an ImageError turned into the BadFrame it describes under BadFramePolicy::skip
  // (rethrown under fail).
  [[nodiscard]] LoadedFrame load(std::size_t index, const RgbdImageExpectations& expect,
                                 BadFramePolicy policy) const;

 private:
  std::filesystem::path root_;
  std::vector<RgbdFrameRecord> records_;
  std::optional<Trajectory> ground_truth_;
};

}  // namespace stillslam
