#pragma once
// Relocalisation of a lost frame (ORB-SLAM2's Relocalization): keyframes that look like the
// frame (bag of words), matched by vocabulary node, a PnP RANSAC pose per candidate, refined
// against more landmarks found by projection, accepted with 50 inliers.
#include "stillslam/loop/keyframe_database.hpp"
#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/map/frame.hpp"
#include "stillslam/matching/landmark_matcher.hpp"
#include "stillslam/tracking/tracking_settings.hpp"

namespace stillslam {

struct RelocalisationResult {
  bool success = false;
  KeyFrame* keyframe = nullptr;  // the candidate that relocalised the frame
  int inliers = 0;
  std::size_t candidates = 0;
};

class Relocalizer {
 public:
  explicit Relocalizer(const TrackingSettings& settings);

  // The frame's bag of words must be computed. The caller holds the map's read lock.
  RelocalisationResult relocalise(Frame& frame, const KeyframeDatabase& database) const;

 private:
  const TrackingSettings& settings_;
  LandmarkMatcher bow_matcher_;
  LandmarkMatcher projection_matcher_;
};

}  // namespace stillslam
