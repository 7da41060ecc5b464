#pragma once
// Geometric verification of loop candidates (ORB-SLAM2's ComputeSim3, with the scale fixed for
// RGB-D): landmark matches by vocabulary node, a rigid transform by RANSAC, then more matches by
// projecting the candidate's neighbourhood with that transform; accepted with enough matches.
#include <optional>
#include <vector>

#include "stillslam/loop/loop_settings.hpp"
#include "stillslam/map/keyframe.hpp"
#include "stillslam/matching/landmark_matcher.hpp"

namespace stillslam {

struct VerifiedLoop {
  KeyFrame* candidate = nullptr;
  SE3 corrected_pose_cw;                  // the new keyframe's pose as the loop says it is
  std::vector<MapPoint*> matches;         // per keypoint of the new keyframe: a loop landmark
  std::vector<MapPoint*> loop_landmarks;  // the candidate neighbourhood's landmarks
  int match_count = 0;
};

class LoopVerifier {
 public:
  explicit LoopVerifier(const LoopSettings& settings);

  // The caller holds the map's read lock.
  std::optional<VerifiedLoop> verify(KeyFrame& keyframe,
                                     const std::vector<KeyFrame*>& candidates) const;

 private:
  const LoopSettings& settings_;
  LandmarkMatcher bow_matcher_;
  LandmarkMatcher projection_matcher_;
};

}  // namespace stillslam
