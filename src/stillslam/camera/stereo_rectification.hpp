#pragma once
// A stereo pair made row-aligned: ORB-SLAM's stereo model (u_right = u - bf / z on the same
// row) holds only for rectified images. An unrectified pair (EuRoC's sensor.yaml, ORB-SLAM3's
// Camera1/Camera2 + Stereo.T_c1_c2) is rectified with OpenCV's cv::stereoRectify (Bouguet's
// method: both cameras rotated half-way onto the baseline, one common pinhole) and remapped
// with cv::initUndistortRectifyMap; a pair that is rectified already is used as it is.
#include <string>
#include <utility>

#include <opencv2/core.hpp>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"

namespace stillslam {

struct StereoCalibration {
  PinholeCamera left;
  PinholeCamera right;
  SE3 left_from_right;  // T_c1_c2: maps points from the right camera into the left camera
};

class StereoRectification {
 public:
  // Rectifies `calibration`. Throws Error naming `source` (the file the calibration came from)
  // for non-finite values, a baseline shorter than 1 mm, cameras of different image sizes or a
  // right camera that is not beside the left one (the baseline must be mostly horizontal).
  static StereoRectification from_calibration(const StereoCalibration& calibration,
                                              const std::string& source);
  // A pair that is rectified already (ORB-SLAM2's Camera.bf, ORB-SLAM3's "Rectified"):
  // `camera` for both images, no remap.
  static StereoRectification already_rectified(const PinholeCamera& camera, double bf);

  // The rectified left camera (ideal pinhole, no distortion), shared by both images.
  [[nodiscard]] const PinholeCamera& camera() const { return camera_; }
  // Baseline (m) times fx of the rectified pair.
  [[nodiscard]] double bf() const { return bf_; }
  // T_left_rectified: maps points from the rectified left camera into the original one. A
  // trajectory of the rectified camera times this is the original left camera's trajectory.
  [[nodiscard]] const SE3& left_from_rectified() const { return left_from_rectified_; }
  // False when rectification moves no pixel (the pair was rectified already).
  [[nodiscard]] bool remaps() const { return !left_map_x_.empty(); }

  // The rectified images of a raw pair (the same Mats when remaps() is false).
  [[nodiscard]] std::pair<cv::Mat, cv::Mat> rectify(const cv::Mat& left,
                                                    const cv::Mat& right) const;

 private:
  PinholeCamera camera_;
  double bf_ = 0.0;
  SE3 left_from_rectified_;
  cv::Mat left_map_x_, left_map_y_, right_map_x_, right_map_y_;
};

}  // namespace stillslam
