#pragma once
// A 3-D point landmark: position, the keyframes that observe it (and at which keypoint), the
// mean viewing direction, the distance range over which ORB can see it at its scale, and the
// most representative descriptor of its observations. Other landmark kinds (lines) get their
// own types beside this one. Thread safety: guarded by the owning Map's mutex, except the
// visibility counters, which tracking bumps while mapping reads them.
#include <atomic>
#include <cstdint>
#include <map>
#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stillslam/map/by_id.hpp"

namespace stillslam {

class KeyFrame;
class ScalePyramid;

// Ordered by keyframe id, so every walk over a landmark's observations is reproducible.
using KeyframeObservations = std::map<KeyFrame*, std::size_t, ById<KeyFrame>>;

class MapPoint {
 public:
  MapPoint(std::uint64_t id, const Eigen::Vector3d& position_world, KeyFrame* reference,
           std::uint64_t created_in_frame);

  [[nodiscard]] std::uint64_t id() const { return id_; }
  [[nodiscard]] const Eigen::Vector3d& position() const { return position_; }
  void set_position(const Eigen::Vector3d& position_world) { position_ = position_world; }

  // --- observations ------------------------------------------------------------------------
  [[nodiscard]] const KeyframeObservations& observations() const { return observations_; }
  // Counts a keyframe once for a monocular keypoint and twice for one with depth (ORB-SLAM).
  [[nodiscard]] int observation_count() const { return observation_count_; }
  void add_observation(KeyFrame* keyframe, std::size_t keypoint);
  // Forgets the keyframe; the point turns bad when fewer than 2 observations remain.
  void erase_observation(KeyFrame* keyframe);
  [[nodiscard]] bool is_observed_by(const KeyFrame* keyframe) const;
  [[nodiscard]] std::optional<std::size_t> index_in(const KeyFrame* keyframe) const;
  [[nodiscard]] KeyFrame* reference_keyframe() const { return reference_; }

  // --- appearance and geometry -----------------------------------------------------------------
  // The observation descriptor with the least median Hamming distance to the others.
  void compute_distinctive_descriptor();
  [[nodiscard]] const cv::Mat& descriptor() const { return descriptor_; }  // 1 x 32 CV_8U
  // For points that have no keyframe observation yet (a frame's temporary depth points).
  void set_descriptor(const cv::Mat& descriptor) { descriptor_ = descriptor.clone(); }
  // Mean viewing direction and the scale-invariance distance range, from the reference
  // keyframe's keypoint octave (ORB-SLAM's UpdateNormalAndDepth).
  void update_normal_and_depth();
  [[nodiscard]] const Eigen::Vector3d& normal() const { return normal_; }
  [[nodiscard]] double min_distance() const { return 0.8 * min_distance_; }
  [[nodiscard]] double max_distance() const { return 1.2 * max_distance_; }
  // Pyramid level at which the point should appear from `distance` away.
  [[nodiscard]] int predict_octave(double distance, const ScalePyramid& pyramid) const;

  // --- visibility statistics (for culling: found / visible) --------------------------------
  void increase_visible(int n = 1) { visible_.fetch_add(n, std::memory_order_relaxed); }
  void increase_found(int n = 1) { found_.fetch_add(n, std::memory_order_relaxed); }
  [[nodiscard]] double found_ratio() const;
  // Whether tracking's pose optimisation accepted this landmark's match in a frame. A landmark
  // rejected frame after frame no longer agrees with the still scene: it has moved (a pushed
  // chair) and local mapping culls it.
  void record_pose_check(bool inlier) {
    if (inlier) {
      consecutive_rejections_.store(0, std::memory_order_relaxed);
    } else {
      consecutive_rejections_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  [[nodiscard]] int consecutive_rejections() const {
    return consecutive_rejections_.load(std::memory_order_relaxed);
  }

  // --- life cycle ------------------------------------------------------------------------------
  [[nodiscard]] bool is_bad() const { return bad_; }
  void set_bad();
  // Moves every observation to `other` (fusing duplicates) and marks this point bad.
  void replace_with(MapPoint* other);
  [[nodiscard]] MapPoint* replaced_by() const { return replaced_by_; }
  [[nodiscard]] std::uint64_t first_keyframe_id() const { return first_keyframe_id_; }
  [[nodiscard]] std::uint64_t created_in_frame() const { return created_in_frame_; }

  // Marks for algorithms that walk the map.
  std::uint64_t track_reference_for_frame = 0;
  std::uint64_t last_frame_seen = 0;
  std::uint64_t local_ba_for_keyframe = 0;
  std::uint64_t fuse_candidate_for_keyframe = 0;
  std::uint64_t loop_point_for_keyframe = 0;
  std::uint64_t corrected_by_keyframe = 0;

 private:
  std::uint64_t id_;
  Eigen::Vector3d position_;
  KeyFrame* reference_;
  std::uint64_t first_keyframe_id_;
  std::uint64_t created_in_frame_;
  KeyframeObservations observations_;
  int observation_count_ = 0;
  cv::Mat descriptor_;
  Eigen::Vector3d normal_ = Eigen::Vector3d::Zero();
  double min_distance_ = 0.0;
  double max_distance_ = 0.0;
  std::atomic<int> visible_{1};
  std::atomic<int> found_{1};
  std::atomic<int> consecutive_rejections_{0};
  bool bad_ = false;
  MapPoint* replaced_by_ = nullptr;
};

}  // namespace stillslam
