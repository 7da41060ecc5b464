#pragma once
// Tracking the local map (ORB-SLAM2's TrackLocalMap): the keyframes that share landmarks with
// the frame, their strongest neighbours, children and parents; their landmarks (points and
// lines) projected into the frame and matched; then the pose refined against all matches, with
// the point and line weights of YPL-SLAM eqs 11-12 averaged over the frames tracked so far.
#include <cstdint>
#include <vector>

#include "stillslam/map/frame.hpp"
#include "stillslam/map/map.hpp"
#include "stillslam/matching/landmark_matcher.hpp"
#include "stillslam/matching/line_landmark_matcher.hpp"
#include "stillslam/optimize/point_line_weights.hpp"
#include "stillslam/tracking/pose_refinement.hpp"
#include "stillslam/tracking/tracking_settings.hpp"

namespace stillslam {

struct LocalMapResult {
  int inliers = 0;  // matches to landmarks (both kinds) observed by keyframes, after optimisation
  int line_inliers = 0;  // of which lines
  int matched_by_projection = 0;
  std::size_t local_keyframes = 0;
  std::size_t local_points = 0;
  std::size_t local_lines = 0;
};

class LocalMapTracker {
 public:
  explicit LocalMapTracker(const TrackingSettings& settings);

  // The caller holds the map's read lock. Sets frame.reference_keyframe.
  LocalMapResult track(Frame& frame, float radius_factor);

  [[nodiscard]] const std::vector<KeyFrame*>& local_keyframes() const { return keyframes_; }
  // The line terms of the pose refinement by the frames tracked so far (for the searches
  // before the local map's, which do not add their frame to the averages).
  [[nodiscard]] LineTerms line_terms() const;

 private:
  void select_local_keyframes(Frame& frame);
  void collect_local_landmarks(const Frame& frame);
  [[nodiscard]] int match_local_lines(Frame& frame);

  const TrackingSettings& settings_;
  LandmarkMatcher matcher_;
  LineLandmarkMatcher line_matcher_;
  PointLineWeighting weighting_;
  std::vector<KeyFrame*> keyframes_;
  std::vector<MapPoint*> points_;
  std::vector<MapLine*> lines_;
};

}  // namespace stillslam
