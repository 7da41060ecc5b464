#pragma once
// A 3-D point landmark: position, the keyframes that observe it (and at which keypoint), the
// mean viewing direction, the distance range over which ORB can see it at its scale, and the
// most representative descriptor of its observations (the bookkeeping every landmark kind
// shares is in landmark.hpp; lines are the other kind, map_line.hpp). Thread safety: guarded by
// the owning Map's mutex, except the visibility counters, which tracking bumps while mapping
// reads them.
#include <cstdint>
#include <optional>
#include <utility>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stillslam/map/landmark.hpp"

namespace stillslam {

class ScalePyramid;

class MapPoint : public Landmark {
 public:
  MapPoint(std::uint64_t id, const Eigen::Vector3d& position_world, KeyFrame* reference,
           std::uint64_t created_in_frame);

  [[nodiscard]] const Eigen::Vector3d& position() const { return position_; }
  void set_position(const Eigen::Vector3d& position_world) { position_ = position_world; }

  // --- observations ------------------------------------------------------------------------
  // Counts a keyframe once for a monocular keypoint and twice for one with depth (ORB-SLAM).
  [[nodiscard]] int observation_count() const { return observation_count_; }
  void add_observation(KeyFrame* keyframe, std::size_t keypoint);
  // Forgets the keyframe; the point turns bad when fewer than 2 observations remain.
  void erase_observation(KeyFrame* keyframe);

  // --- appearance and geometry -----------------------------------------------------------------
  // The observation descriptor with the least median Hamming distance to the others.
  void compute_distinctive_descriptor();
  // Mean viewing direction and the scale-invariance distance range, from the reference
  // keyframe's keypoint octave (ORB-SLAM's UpdateNormalAndDepth).
  void update_normal_and_depth();
  [[nodiscard]] const Eigen::Vector3d& normal() const { return normal_; }
  // The range as UpdateNormalAndDepth measured it, before the 0.8 / 1.2 margins (map files).
  [[nodiscard]] std::pair<double, double> measured_distance_range() const {
    return {min_distance_, max_distance_};
  }
  // A point read from a map file keeps the normal and range it was saved with.
  void restore_normal_and_depth(const Eigen::Vector3d& normal, double min_distance,
                                double max_distance);
  [[nodiscard]] double min_distance() const { return 0.8 * min_distance_; }
  [[nodiscard]] double max_distance() const { return 1.2 * max_distance_; }
  // Pyramid level at which the point should appear from `distance` away.
  [[nodiscard]] int predict_octave(double distance, const ScalePyramid& pyramid) const;

  // --- life cycle ------------------------------------------------------------------------------
  void set_bad();
  // Moves every observation to `other` (fusing duplicates) and marks this point bad.
  void replace_with(MapPoint* other);
  [[nodiscard]] MapPoint* replaced_by() const { return replaced_by_; }

  // Marks for algorithms that walk the map (beside Landmark's).
  std::uint64_t fuse_candidate_for_keyframe = 0;
  std::uint64_t loop_point_for_keyframe = 0;
  std::uint64_t corrected_by_keyframe = 0;

 private:
  Eigen::Vector3d position_;
  int observation_count_ = 0;
  Eigen::Vector3d normal_ = Eigen::Vector3d::Zero();
  double min_distance_ = 0.0;
  double max_distance_ = 0.0;
  MapPoint* replaced_by_ = nullptr;
};

}  // namespace stillslam
