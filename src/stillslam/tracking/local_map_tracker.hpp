#pragma once
// Tracking the local map (ORB-SLAM2's TrackLocalMap): the keyframes that share landmarks with
// the frame, their strongest neighbours, children and parents; their landmarks projected into
// the frame and matched; then the pose refined against all matches.
#include <cstdint>
#include <vector>

#include "stillslam/map/frame.hpp"
#include "stillslam/map/map.hpp"
#include "stillslam/matching/landmark_matcher.hpp"
#include "stillslam/tracking/tracking_settings.hpp"

namespace stillslam {

struct LocalMapResult {
  int inliers = 0;  // matches to landmarks observed by keyframes, after optimisation
  int matched_by_projection = 0;
  std::size_t local_keyframes = 0;
  std::size_t local_points = 0;
};

class LocalMapTracker {
 public:
  explicit LocalMapTracker(const TrackingSettings& settings);

  // The caller holds the map's read lock. Sets frame.reference_keyframe.
  LocalMapResult track(Frame& frame, float radius_factor);

  [[nodiscard]] const std::vector<KeyFrame*>& local_keyframes() const { return keyframes_; }

 private:
  void select_local_keyframes(Frame& frame);
  void collect_local_points(const Frame& frame);

  const TrackingSettings& settings_;
  LandmarkMatcher matcher_;
  std::vector<KeyFrame*> keyframes_;
  std::vector<MapPoint*> points_;
};

}  // namespace stillslam
