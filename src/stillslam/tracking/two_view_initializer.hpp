#pragma once
// Monocular map initialisation (ORB-SLAM, Mur-Artal et al. 2015, sec. IV; ORB-SLAM2's
// MonocularInitialization and CreateInitialMapMonocular): a reference frame is held until a
// later frame matches it well enough for a two-view reconstruction (solve/
// two_view_reconstruction.hpp); the two become the first keyframes, the triangulated matches the
// first landmarks, a global bundle adjustment refines both, and the map is scaled so that the
// first keyframe's median scene depth is 1.
#include <optional>
#include <vector>

#include "stillslam/features/orb_matcher.hpp"
#include "stillslam/solve/two_view_reconstruction.hpp"
#include "stillslam/tracking/map_initializer.hpp"
#include "stillslam/tracking/monocular_initializer_settings.hpp"

namespace stillslam {

// One match between the reference frame and the current one, with the keypoints' indices.
struct InitialMatch {
  std::size_t reference = 0;
  std::size_t current = 0;
};

// ORB-SLAM2's SearchForInitialization, over every octave: each reference keypoint is looked for
// at its octave +-1 in `current` within `radius` of `centres[i]` (its last matched position),
// accepted at distance <= th_low and best < ratio * second, one reference keypoint per current one
// (the closer wins), and kept when its rotation agrees with the dominant ones.
std::vector<InitialMatch> match_for_initialisation(const OrbFeatures& reference,
                                                   const OrbFeatures& current,
                                                   const std::vector<cv::Point2f>& centres,
                                                   float radius, float ratio,
                                                   const OrbMatcherSettings& matcher);

class TwoViewInitializer final : public MapInitializer {
 public:
  TwoViewInitializer(Map& map, const Vocabulary& vocabulary, MonocularInitializerSettings settings,
                     OrbMatcherSettings matcher);
  std::vector<KeyFrame*> initialise(Frame& frame) override;

  // The last two-view attempt (for tests and logs); nullopt before the first.
  [[nodiscard]] const std::optional<solve::TwoViewReconstruction>& last_attempt() const {
    return last_attempt_;
  }

 private:
  void take_as_reference(const Frame& frame);
  // Bundle-adjusts and scales the reconstruction and builds the map from it; empty when the
  // adjusted map keeps too few landmarks or has no positive median depth.
  std::vector<KeyFrame*> build_map(Frame& frame, const std::vector<InitialMatch>& matches,
                                   const solve::TwoViewReconstruction& reconstruction);

  Map& map_;
  const Vocabulary& vocabulary_;
  MonocularInitializerSettings settings_;
  OrbMatcherSettings matcher_;
  std::optional<Frame> reference_;
  std::vector<cv::Point2f> centres_;  // per reference keypoint: where to look for it next
  std::optional<solve::TwoViewReconstruction> last_attempt_;
};

}  // namespace stillslam
