#pragma once
// Parameters of monocular map initialisation (tracking/two_view_initializer.hpp), ORB-SLAM2's
// values as defaults.
#include "stillslam/solve/two_view_reconstruction.hpp"

namespace stillslam {

struct MonocularInitializerSettings {
  int min_features = 100;  // a frame with fewer keypoints cannot take part (ORB-SLAM2: > 100)
  int min_matches = 100;   // fewer matches to the reference: the current frame replaces it
  float search_radius_px = 100.0F;  // around the last matched position (SearchForInitialization)
  float match_ratio = 0.9F;         // Lowe's ratio for these matches (ORB-SLAM2: 0.9)
  int bundle_iterations = 20;       // the global BA of the first two keyframes
  int min_landmarks = 100;  // landmarks the second keyframe must keep after that BA (ORB-SLAM2)
  solve::TwoViewSettings two_view;
};

}  // namespace stillslam
