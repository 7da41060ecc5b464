// The Initializer.* keys: monocular map initialisation from two views (tracking/
// two_view_initializer.hpp), ORB-SLAM's values as defaults.
#include "stillslam/settings/setting_key_builders.hpp"

namespace stillslam {

std::vector<SettingKey> monocular_setting_keys() {
  using namespace setting_keys;  // NOLINT(google-build-using-namespace): the table's vocabulary
  std::vector<SettingKey> keys;
  keys.push_back(int_key(
      "Initializer.minMatches",
      "monocular: matches to the reference frame needed to try a two-view reconstruction "
      "(fewer: this frame becomes the reference), >= 1",
      kAtLeastOne, [](auto& s) -> auto& { return s.monocular_initializer.min_matches; }));
  keys.push_back(int_key(
      "Initializer.iterations",
      "monocular: RANSAC samples shared by the homography and fundamental estimates, >= 1",
      kAtLeastOne,
      [](auto& s) -> auto& { return s.monocular_initializer.two_view.ransac_iterations; }));
  keys.push_back(real_key(
      "Initializer.sigma", {},
      "monocular: keypoint position noise (px) the model scores assume, > 0", kPositive,
      [](auto& s) -> auto& { return s.monocular_initializer.two_view.sigma_px; }));
  keys.push_back(real_key(
      "Initializer.homographyRatio", {},
      "monocular: R_H = S_H / (S_H + S_F) above this reconstructs from the homography, else "
      "from the fundamental matrix (ORB-SLAM: 0.45), in [0, 1]",
      kUnitInterval,
      [](auto& s) -> auto& { return s.monocular_initializer.two_view.homography_ratio; }));
  keys.push_back(real_key(
      "Initializer.minParallax", {},
      "monocular: the parallax (degrees) the initial points must reach, >= 0", kNonNegativeReal,
      [](auto& s) -> auto& { return s.monocular_initializer.two_view.min_parallax_deg; }));
  keys.push_back(int_key(
      "Initializer.minTriangulated",
      "monocular: points the two-view reconstruction must triangulate, >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.monocular_initializer.two_view.min_triangulated; }));
  return keys;
}

}  // namespace stillslam
