#pragma once
// One tracked image: its features (keypoints and, when lines are on, line segments), the depth
// measured at each, and which landmark each was matched to. Frames are transient; a keyframe
// copies what it needs.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "stillslam/features/line_extractor.hpp"
#include "stillslam/features/orb_extractor.hpp"
#include "stillslam/geometry/plucker_line.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/loop/bow_vector.hpp"
#include "stillslam/map/camera_rig.hpp"
#include "stillslam/optimize/point_line_weights.hpp"

namespace stillslam {

class MapLine;
class MapPoint;
class KeyFrame;

struct FrameSemantics {
  bool dynamic_frame = false;
  cv::Mat dynamic_mask;  // CV_8U, 255 = a moving object; shared, never written after the frame
};

// Per-segment measurements (empty when Lines.enabled is 0): the segments with their LBD
// descriptors, and each one's 3-D segment in the camera frame fitted to the depth along it
// (solve/line_triangulation), nullopt where the depth does not support a line.
struct LineObservations {
  LineFeatures features;
  std::vector<std::optional<LineSegment3d>> from_depth;

  [[nodiscard]] std::size_t size() const { return features.size(); }
};

// Per-keypoint measurements shared by frames and keyframes.
struct FeatureObservations {
  OrbFeatures features;
  std::vector<float> depth;    // metres at the keypoint, <= 0 when the sensor has none
  std::vector<float> u_right;  // u - bf / depth, < 0 when there is no depth (ORB-SLAM2)
  BowVector bow;               // filled on demand (relocalisation, keyframes)
  FeatureVector feature_vector;
  LineObservations lines;

  [[nodiscard]] std::size_t size() const { return features.size(); }
  [[nodiscard]] bool has_depth(std::size_t i) const { return depth[i] > 0.0F; }
};

class Frame {
 public:
  Frame(std::uint64_t id, double timestamp, std::shared_ptr<const CameraRig> rig,
        FeatureObservations observations);

  [[nodiscard]] std::uint64_t id() const { return id_; }
  [[nodiscard]] double timestamp() const { return timestamp_; }
  [[nodiscard]] const CameraRig& rig() const { return *rig_; }
  [[nodiscard]] const std::shared_ptr<const CameraRig>& rig_ptr() const { return rig_; }
  [[nodiscard]] const FeatureObservations& observations() const { return observations_; }
  [[nodiscard]] FeatureObservations& observations() { return observations_; }
  [[nodiscard]] const OrbFeatures& features() const { return observations_.features; }
  [[nodiscard]] std::size_t size() const { return observations_.size(); }

  // T_camera_world once tracked.
  [[nodiscard]] const std::optional<SE3>& pose() const { return pose_cw_; }
  void set_pose(const SE3& pose_cw) { pose_cw_ = pose_cw; }
  [[nodiscard]] Eigen::Vector3d camera_centre() const { return pose_cw_->inverse().translation(); }

  // Landmark matched to keypoint i (nullptr when none) and whether the last pose optimisation
  // rejected that match.
  std::vector<MapPoint*> landmarks;
  std::vector<bool> outliers;
  // The same for line segment i.
  std::vector<MapLine*> line_landmarks;
  std::vector<bool> line_outliers;

  // lambda_p and lambda_l (eqs 11-12) as the tracker weighed this image's terms; a keyframe
  // keeps them for bundle adjustment. Points only: {1, 0}.
  PointLineWeights term_weights;

  // Reference keyframe: the one sharing most landmarks with this frame.
  KeyFrame* reference_keyframe = nullptr;

  // What dynamic-feature rejection found (the lightweight paper's eq. 3 flag, and the image of
  // moving objects' masks, empty for a frame that is not dynamic); the keypoints on moving
  // objects are already gone from the observations.
  FrameSemantics semantics;

  [[nodiscard]] std::size_t matched_landmarks() const;
  [[nodiscard]] std::size_t matched_lines() const;
  void clear_landmarks();  // of both kinds

 private:
  std::uint64_t id_;
  double timestamp_;
  std::shared_ptr<const CameraRig> rig_;
  FeatureObservations observations_;
  std::optional<SE3> pose_cw_;
};

}  // namespace stillslam
