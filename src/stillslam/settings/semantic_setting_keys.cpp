// The keys of the semantics and dynamics stages: which detector, which class policy, how masks
// are made, and which dynamic-feature strategy with which thresholds.
#include <algorithm>
#include <string>

#include "stillslam/semantics/coco_classes.hpp"
#include "stillslam/semantics/depth_segments.hpp"
#include "stillslam/semantics/instance_masks.hpp"
#include "stillslam/settings/setting_key_builders.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

using namespace setting_keys;  // NOLINT(google-build-using-namespace): the table's vocabulary

constexpr Rule<double> kSigmoidRange{[](double x) { return x >= 0.5 && x < 1.0; },
                                     "must be in [0.5, 1): eq. 4 gives T > 0.5"};

template <typename Field>
SettingKey text_key(std::string name, std::string help, Field field) {
  return {std::move(name),
          {},
          std::move(help),
          false,
          [field](Settings& s, const SettingValue& v) { field(s) = v.as_string(); },
          [field](const Settings& s) { return std::string(field(s)); }};
}

SettingKey strategy_key() {
  return {"Dynamics.strategy",
          {},
          "which keypoints on moving objects are rejected: none (ORB-SLAM), yolov7_epipolar, "
          "ypl, mobility, combined (default) or ground_truth (the sequence's own masks.txt: "
          "an evaluation aid)",
          false,
          [](Settings& s, const SettingValue& v) {
            try {
              s.dynamics.strategy = parse_dynamic_strategy(v.as_string());
            } catch (const Error& error) {
              throw SettingValueProblem(error.what());
            }
          },
          [](const Settings& s) { return std::string(to_string(s.dynamics.strategy)); }};
}

SettingKey score_threshold_key() {
  return {"Semantics.scoreThreshold",
          {},
          "detections below this score are dropped, in (0, 1); unset = the model's default",
          false,
          [](Settings& s, const SettingValue& v) {
            if (v.kind != SettingValue::Kind::integer && v.kind != SettingValue::Kind::real &&
                v.text.empty()) {
              s.detector.score_threshold.reset();  // describe() prints the unset value empty
              return;
            }
            const double value = v.as_real();
            check(kOpenUnitInterval, value);
            s.detector.score_threshold = static_cast<float>(value);
          },
          [](const Settings& s) {
            return s.detector.score_threshold ? print_real(*s.detector.score_threshold)
                                              : std::string();
          }};
}

SettingKey policy_key() {
  return {"Semantics.policy",
          {},
          "class policy preset: ypl (YPL-SLAM Table 1, default) or lightweight (the substation "
          "paper's 20 classes and mobilities)",
          false,
          [](Settings& s, const SettingValue& v) {
            try {
              s.class_policy.use_preset(v.as_string());
            } catch (const Error& error) {
              throw SettingValueProblem(error.what());
            }
          },
          [](const Settings& s) { return s.class_policy.name(); }};
}

// Semantics.class.<name> for every COCO class, spaces written as underscores.
SettingKey class_key(std::string_view coco_name) {
  std::string key_name(coco_name);
  std::replace(key_name.begin(), key_name.end(), ' ', '_');
  const std::string name(coco_name);
  return {"Semantics.class." + key_name,
          {},
          "motion of '" + name +
              "': dynamic | potentially_dynamic | static_object [:mobility], a mobility in "
              "[0, 1], or unlisted",
          false,
          [name](Settings& s, const SettingValue& v) {
            try {
              s.class_policy.set(name, parse_class_motion(v.as_string()));
            } catch (const Error& error) {
              throw SettingValueProblem(error.what());
            }
          },
          [name](const Settings& s) { return format_class_motion(s.class_policy.lookup(name)); }};
}

}  // namespace

std::vector<SettingKey> semantic_setting_keys() {
  std::vector<SettingKey> keys;
  keys.push_back(strategy_key());
  keys.push_back(real_key(
      "Dynamics.epipolarThreshold", {},
      "epipolar distance (px) above which a point in a movable object's box is moving (ε), > 0",
      kPositive, [](auto& s) -> auto& { return s.dynamics.epipolar.threshold_px; }));
  keys.push_back(int_key(
      "Dynamics.epipolarFrameGap",
      "the epipolar test follows keypoints back this many frames (1 = the previous frame), >= 1",
      kAtLeastOne, [](auto& s) -> auto& { return s.dynamics.epipolar.frame_gap; }));
  keys.push_back(real_key(
      "Dynamics.regionStateThreshold", {},
      "a potentially dynamic region is moving when eq. 4's T exceeds this, in [0.5, 1)",
      kSigmoidRange, [](auto& s) -> auto& { return s.dynamics.region_state.moving_threshold; }));
  keys.push_back(real_key(
      "Dynamics.mobilityThreshold", {},
      "initial m_th of eq. 1: points in masks with a higher mobility are dynamic, in [0, 1]",
      kUnitInterval, [](auto& s) -> auto& { return s.dynamics.mobility.initial_threshold; }));
  keys.push_back(real_key(
      "Dynamics.mobilityStep", {}, "how much m_th rises while too few static points remain, > 0",
      kPositive, [](auto& s) -> auto& { return s.dynamics.mobility.step; }));
  keys.push_back(int_key(
      "Dynamics.minStaticPoints", "static points pose estimation needs before m_th rises, >= 0",
      kNonNegative, [](auto& s) -> auto& { return s.dynamics.mobility.min_static_points; }));
  keys.push_back(text_key(
      "Semantics.model",
      "object detector model (stillslam detect --list-models), default "
      "yolox_nano; depth_segments = no network, object-sized surfaces cut from the depth",
      [](auto& s) -> auto& { return s.detector.model; }));
  keys.push_back(real_key(
      "Semantics.nmsThreshold", {}, "per-class NMS IoU, in [0, 1]", kUnitInterval,
      [](auto& s) -> auto& { return s.detector.nms_iou_threshold; }));
  keys.push_back(score_threshold_key());
  keys.push_back(real_key(
      "Semantics.waitBudgetMs", {},
      "real-time mode: how long tracking waits for its frame's detections (ms), >= 0; then "
      "the newest earlier ones are carried forward",
      kNonNegativeReal, [](auto& s) -> auto& { return s.detector.wait_budget_ms; }));
  keys.push_back(real_key(
      "Dynamics.carriedMaskMaxAgeMs", {},
      "real-time mode: detections carried (warped) from an earlier frame are used up to this "
      "age (ms), >= 0; older ones are not used",
      kNonNegativeReal, [](auto& s) -> auto& { return s.dynamics.carried_max_age_ms; }));
  keys.push_back(real_key(
      "Dynamics.missedDetectionHoldMs", {},
      "a person detected earlier whom no detection of this frame overlaps is carried to it "
      "(re-cut from its depth) up to this long after the detector last saw them (ms), >= 0; "
      "0 = off",
      kNonNegativeReal, [](auto& s) -> auto& { return s.dynamics.missed_hold_ms; }));
  keys.push_back({"Semantics.modelsDir",
                  {},
                  "folder with the model files; empty = $STILLSLAM_MODELS_DIR or the defaults",
                  false,
                  [](Settings& s, const SettingValue& v) { s.detector.models_dir = v.as_string(); },
                  [](const Settings& s) { return s.detector.models_dir.string(); }});
  keys.push_back(flag_key(
      "Semantics.trimPadding",
      "1 = letterboxed models of any input size get the native input minus the padding, "
      "rounded up to a multiple of 32 (default); 0 = always the native size",
      [](auto& s) -> auto& { return s.detector.trim_padding; }));
  keys.push_back(flag_key(
      "Semantics.depthMasks", "1 = segment box-only detections from depth (default), 0 = boxes",
      [](auto& s) -> auto& { return s.masks.depth_masks; }));
  keys.push_back(flag_key(
      "Semantics.maskHiddenLayers",
      "1 = a strong depth layer behind a person's, in his box and not the background, becomes "
      "a detection of its own (class hidden_layer, judged by the epipolar test; default); 0 = "
      "off",
      [](auto& s) -> auto& { return s.masks.depth.hidden.enabled; }));
  keys.push_back(int_key(
      "Dynamics.maskMarginPx",
      "a keypoint this close (px) to a moving object's mask is on the object, >= 0", kNonNegative,
      [](auto& s) -> auto& { return s.dynamics.mask_margin_px; }));
  keys.push_back(real_key(
      "Dynamics.maskMarginBehindSigmas", {},
      "a keypoint in the mask margin whose depth lies this many depth-noise sigmas behind the "
      "mask's nearest depth there is background, >= 0; 0 = the margin alone decides",
      kNonNegativeReal, [](auto& s) -> auto& { return s.dynamics.margin_behind_sigmas; }));
  keys.push_back(flag_key(
      "Dynamics.regionOwnPoints",
      "1 = combined judges a potentially dynamic region by its own keypoints, not those in a "
      "person's mask in front of it; 0 = all in its mask (default)",
      [](auto& s) -> auto& { return s.dynamics.region_own_points; }));
  keys.push_back(real_key(
      "Semantics.maskAreaRatio", {},
      "t_o of eq. 4: a mask covering less of its box than this is replaced by the box, in [0, 1]",
      kUnitInterval, [](auto& s) -> auto& { return s.masks.fusion.min_area_ratio; }));
  keys.push_back(real_key(
      "Semantics.maskGrowthShare", {},
      "how far a depth-layer mask may grow past its box through depth-continuous pixels, as a "
      "share of the box's size, in [0, 1]; 0 = masks stay in their boxes",
      kUnitInterval, [](auto& s) -> auto& { return s.masks.growth.max_share; }));
  keys.push_back(real_key(
      "Semantics.maskSurfaceStep", {},
      "> 0: a depth-layer mask keeps what its core reaches over one surface (neighbouring "
      "depths within this share of the depth); 0 = anything in the depth band, >= 0",
      kNonNegativeReal, [](auto& s) -> auto& { return s.masks.depth.surface_step_relative; }));
  keys.push_back(real_key(
      "Semantics.maskSupportSigmas", {},
      "a depth-layer mask loses the plane its object stands on (fitted in the box's floor "
      "rows, off the box's core): pixels within this many depth-noise sigmas of it, >= 0; "
      "0 = keep them",
      kNonNegativeReal, [](auto& s) -> auto& { return s.masks.depth.support.sigmas; }));
  keys.push_back(real_key(
      "Semantics.segmentJump", {},
      "depth_segments: neighbours whose depths differ by more than this share are two "
      "surfaces, > 0",
      kPositive, [](auto& s) -> auto& { return s.masks.segments.jump_relative; }));
  keys.push_back(real_key(
      "Semantics.segmentCrease", {},
      "depth_segments: change of the inverse depth's relative gradient (1/px) that is a crease "
      "between two planes, > 0",
      kPositive, [](auto& s) -> auto& { return s.masks.segments.crease_relative_gradient; }));
  keys.push_back(real_key(
      "Semantics.segmentMinArea", {},
      "depth_segments: smallest surface proposed as an object, share of the image, in [0, 1]",
      kUnitInterval, [](auto& s) -> auto& { return s.masks.segments.min_area_share; }));
  keys.push_back(real_key(
      "Semantics.segmentMaxArea", {},
      "depth_segments: largest surface proposed as an object, share of the image, in [0, 1]",
      kUnitInterval, [](auto& s) -> auto& { return s.masks.segments.max_area_share; }));
  keys.push_back(policy_key());
  for (std::string_view name : coco_class_names()) {
    keys.push_back(class_key(name));
  }
  keys.push_back(class_key(kDepthSegmentClass));  // what Semantics.model=depth_segments finds
  keys.push_back(class_key(kHiddenLayerClass));   // a layer behind a person (instance_masks.hpp)
  return keys;
}

}  // namespace stillslam
