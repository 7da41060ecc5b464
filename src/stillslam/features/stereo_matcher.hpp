#pragma once
// Depth from a rectified stereo pair at the left image's keypoints, as ORB-SLAM2's
// Frame::ComputeStereoMatches computes it (Mur-Artal & Tardós 2017, ORB-SLAM2 section III-A:
// "for each ORB in the left image we search for a match in the right image ... along the same
// row ... we refine the match with sub-pixel accuracy using SAD"):
//  1. right keypoints are indexed by the rows they may match, a band of 2 x scale(octave) rows;
//  2. each left keypoint takes the right keypoint of a neighbouring octave in its band and inside
//     the disparity limits with the smallest ORB descriptor distance (below the threshold);
//  3. the column is refined by sum-of-absolute-differences of an 11 x 11 window (intensities
//     relative to the window's centre) on the keypoint's pyramid level, over +-L pixels, and a
//     parabola through the best SAD and its neighbours gives the sub-pixel offset;
//  4. matches whose SAD exceeds 1.5 x 1.4 x the median SAD (a robust sigma) are dropped.
// Depth is bf / disparity; u_right the refined right column.
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/features/orb_extractor.hpp"

namespace stillslam {

struct StereoMatcherSettings {
  // Largest ORB descriptor distance of a match: ORB-SLAM2's (TH_HIGH + TH_LOW) / 2.
  int max_descriptor_distance = 75;
  int window_radius = 5;  // w: the SAD window is (2w+1)^2 pixels of the keypoint's level
  int search_radius = 5;  // L: SAD offsets tried around the descriptor match, in level pixels
  // Depth limits (m) that bound the disparity: min_depth = 0 means one baseline (ORB-SLAM2's
  // minZ = b, the largest disparity is then fx); max_depth = 0 means no limit (disparity > 0).
  double min_depth = 0.0;
  double max_depth = 0.0;
  // A match is an outlier when its SAD exceeds this times the median SAD (ORB-SLAM2: 1.5 x 1.4).
  double outlier_sad_factor = 1.5 * 1.4;
};

struct StereoMatches {
  std::vector<float> depth;    // metres per left keypoint; <= 0 where none was found
  std::vector<float> u_right;  // refined right column (level-0 pixels); -1 where none was found
  int matched = 0;
};

class StereoMatcher {
 public:
  // `bf`: baseline (m) times fx of the rectified pair; `fx` the rectified focal length.
  StereoMatcher(StereoMatcherSettings settings, double bf, double fx);

  // `left_levels` / `right_levels`: the pyramid images the features were extracted from
  // (ScalePyramid::build of the rectified grey images).
  [[nodiscard]] StereoMatches match(const OrbFeatures& left,
                                    const std::vector<cv::Mat>& left_levels,
                                    const OrbFeatures& right,
                                    const std::vector<cv::Mat>& right_levels) const;

  [[nodiscard]] const StereoMatcherSettings& settings() const { return settings_; }

 private:
  StereoMatcherSettings settings_;
  double bf_;
  double min_disparity_;
  double max_disparity_;
};

}  // namespace stillslam
