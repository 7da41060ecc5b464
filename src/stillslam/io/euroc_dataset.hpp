#pragma once
// EuRoC MAV sequences in the ASL layout: mav0/cam0, mav0/cam1 (data.csv "#timestamp [ns],
// filename", data/*.png, sensor.yaml) and optional mav0/state_groundtruth_estimate0/data.csv.
// The index is read up front; images are decoded lazily.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/geometry/stamped_pose.hpp"

namespace stillslam {

// One camera's sensor.yaml.
struct EurocCamera {
  PinholeCamera camera;  // intrinsics [fu fv cu cv], resolution, radial-tangential distortion
  SE3 body_from_camera;  // T_BS: maps points from the camera (sensor) frame into the body (IMU)
  double rate_hz = 0.0;
};

// Reads an ASL sensor.yaml of a pinhole camera with radial-tangential distortion. The file is
// YAML but not OpenCV FileStorage YAML (no %YAML:1.0 line), so the header is supplied before
// OpenCV parses it. Throws Error naming the file and key for a missing or malformed key, another
// camera or distortion model, or a T_BS that is not a rigid transform.
EurocCamera read_euroc_camera(const std::filesystem::path& sensor_yaml);

// Reads state_groundtruth_estimate0/data.csv (timestamp [ns], p_RS_R xyz, q_RS wxyz, then
// velocity and biases, which are not used) and returns the pose of the camera whose T_BS is
// `body_from_camera`: T_R_C = T_R_S * T_S_C, with S the body (IMU) frame the estimate is given
// for. Timestamps in seconds. Throws Error naming the file and line.
Trajectory read_euroc_ground_truth(const std::filesystem::path& csv, const SE3& body_from_camera);

struct StereoFrameRecord {
  std::size_t index = 0;
  std::int64_t timestamp_ns = 0;     // as in data.csv; cam0 and cam1 share it
  double timestamp = 0.0;            // seconds
  std::filesystem::path left_path;   // cam0, absolute
  std::filesystem::path right_path;  // cam1, absolute
};

struct StereoFrame {
  std::size_t index = 0;
  double timestamp = 0.0;
  cv::Mat left;   // CV_8UC1
  cv::Mat right;  // CV_8UC1
  std::filesystem::path left_path;
  std::filesystem::path right_path;
};

class EurocDataset {
 public:
  // `root` is the sequence folder holding mav0/, or mav0/ itself. cam0 and cam1 are hardware
  // synchronised, so frames pair by equal timestamps; an image without a partner is left out
  // and counted. Throws Error naming the file for a missing folder or file, a malformed or
  // unordered data.csv line, a listed image that does not exist, and zero stereo pairs.
  static EurocDataset open(const std::filesystem::path& root);

  [[nodiscard]] const std::filesystem::path& root() const { return root_; }  // the mav0 folder
  [[nodiscard]] std::size_t size() const { return records_.size(); }
  [[nodiscard]] const StereoFrameRecord& record(std::size_t index) const {
    return records_.at(index);
  }
  [[nodiscard]] const std::vector<StereoFrameRecord>& records() const { return records_; }
  [[nodiscard]] const EurocCamera& left_camera() const { return left_; }
  [[nodiscard]] const EurocCamera& right_camera() const { return right_; }
  // T_cam0_cam1: maps points from the right camera into the left camera.
  [[nodiscard]] SE3 left_from_right() const {
    return left_.body_from_camera.inverse() * right_.body_from_camera;
  }
  // cam0's camera-to-world poses, when the sequence has a ground-truth estimate.
  [[nodiscard]] const std::optional<Trajectory>& ground_truth() const { return ground_truth_; }
  [[nodiscard]] std::size_t unpaired_left() const { return unpaired_left_; }
  [[nodiscard]] std::size_t unpaired_right() const { return unpaired_right_; }

  // Decodes one stereo pair; throws Error naming the image for a missing or undecodable file,
  // a size other than the camera's resolution, or an image that is not 8-bit grey.
  [[nodiscard]] StereoFrame load(std::size_t index) const;

 private:
  std::filesystem::path root_;
  EurocCamera left_;
  EurocCamera right_;
  std::vector<StereoFrameRecord> records_;
  std::optional<Trajectory> ground_truth_;
  std::size_t unpaired_left_ = 0;
  std::size_t unpaired_right_ = 0;
};

}  // namespace stillslam
