#pragma once
// Geometric verification of loop candidates (ORB-SLAM2's ComputeSim3): landmark matches by
// vocabulary node, the transform between the two keyframes (rigid for RGB-D/stereo, a refined
// similarity for monocular: loop_transform_estimator), then more matches by projecting the
// candidate's neighbourhood with that transform; accepted with enough matches.
#include <optional>
#include <vector>

#include "stillslam/loop/loop_settings.hpp"
#include "stillslam/loop/loop_transform_estimator.hpp"
#include "stillslam/map/keyframe.hpp"
#include "stillslam/matching/landmark_matcher.hpp"

namespace stillslam {

struct VerifiedLoop {
  KeyFrame* candidate = nullptr;
  // The new keyframe's pose as the loop says it is: S_kc T_cw, a similarity in monocular maps
  // (scale 1 otherwise). scale_free_pose() of it is the keyframe's rigid pose after the loop.
  Sim3 corrected_S_cw;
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
  LoopTransformEstimator transform_estimator_;
  LandmarkMatcher bow_matcher_;
  LandmarkMatcher projection_matcher_;
};

}  // namespace stillslam
