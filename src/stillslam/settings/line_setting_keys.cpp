// The keys of the line features (YPL-SLAM sections 3.4-3.5): on/off, detector, limits, matching
// and the point/line weights.
#include <string>

#include "stillslam/settings/setting_key_builders.hpp"

namespace stillslam {

std::vector<SettingKey> line_setting_keys() {
  using namespace setting_keys;  // NOLINT(google-build-using-namespace): the table's vocabulary
  std::vector<SettingKey> keys;
  keys.push_back(flag_key(
      "Lines.enabled",
      "1 = line segments of the static background are tracked and mapped "
      "beside the points (YPL-SLAM), 0 = points only (default)",
      [](auto& s) -> auto& { return s.lines.enabled; }));
  keys.push_back(choice_key(
      "Lines.detector", "line segment detector: lsd (the paper's, default) or fld (faster)",
      "lsd or fld", [](auto& s) -> auto& { return s.lines.extractor.detector; },
      [](const std::string& name) { return line_detector_from_string(name); }));
  keys.push_back(real_key(
      "Lines.minLength", {}, "shorter segments are dropped (level-0 pixels), > 0", kPositive,
      [](auto& s) -> auto& { return s.lines.extractor.min_length; }));
  keys.push_back(int_key(
      "Lines.maxLines", "the longest segments kept per frame, >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.lines.extractor.max_lines; }));
  keys.push_back(int_key(
      "Lines.maskMargin", "pixels around the dynamic mask where segments are cut too, >= 0",
      kNonNegative, [](auto& s) -> auto& { return s.lines.extractor.mask_margin; }));
  keys.push_back(int_key(
      "Lines.matchMaxDistance", "largest LBD Hamming distance of a line match, >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.lines.matcher.max_distance; }));
  keys.push_back(real_key(
      "Lines.matchRatio", {}, "nearest-neighbour ratio of line matching (section 3.4), in [0, 1]",
      kUnitInterval, [](auto& s) -> auto& { return s.lines.matcher.nn_ratio; }));
  keys.push_back(real_key(
      "Lines.maxAngleDifference", {},
      "largest angle between a predicted and a matched segment (degrees), > 0", kPositive,
      [](auto& s) -> auto& { return s.lines.matcher.max_angle_difference_deg; }));
  keys.push_back(real_key(
      "Lines.minOverlap", {}, "least overlap of a predicted and a matched segment, in [0, 1]",
      kUnitInterval, [](auto& s) -> auto& { return s.lines.matcher.min_overlap; }));
  keys.push_back(real_key(
      "Lines.maxLineDistance", {},
      "largest distance of a matched segment's midpoint from the predicted line (pixels), >= 0",
      kNonNegativeReal, [](auto& s) -> auto& { return s.lines.matcher.max_line_distance; }));
  keys.push_back(choice_key(
      "Lines.weightRule",
      "how the point and line weights come from eq 11: anchored (lambda_p = 1, lambda_l = "
      "min(1, mean M_p), default) or paper (eq 12 as printed)",
      "anchored or paper", [](auto& s) -> auto& { return s.lines.weights.rule; },
      [](const std::string& name) { return line_weight_rule_from_string(name); }));
  keys.push_back(real_key(
      "Lines.weightMu", {}, "mu of eq 11 (weight of the dynamic area), >= 0", kNonNegativeReal,
      [](auto& s) -> auto& { return s.lines.weights.mu; }));
  keys.push_back(real_key(
      "Lines.weightRatioLimit", {}, "r of eq 12 (paper rule), >= 0", kNonNegativeReal,
      [](auto& s) -> auto& { return s.lines.weights.ratio_limit; }));
  keys.push_back(real_key(
      "Lines.huberDelta", {}, "delta of eq 10 on a line's endpoint distances (pixels), > 0",
      kPositive, [](auto& s) -> auto& { return s.lines.weights.huber_delta_px; }));
  return keys;
}

}  // namespace stillslam
