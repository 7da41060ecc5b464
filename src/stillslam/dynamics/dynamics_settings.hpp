#pragma once
// Settings of dynamic-feature rejection, with the papers' defaults where they give one.
#include <filesystem>
#include <string_view>

#include "stillslam/solve/fundamental_ransac.hpp"

namespace stillslam {

// Dynamics.strategy: which paper's method decides which keypoints are on moving objects.
enum class DynamicStrategy {
  none,             // ORB-SLAM: every keypoint is used
  yolov7_epipolar,  // Hu, Li, Shen: points in movable objects' boxes that violate the epipolar
                    // constraint (eq. 11) are dropped
  ypl,              // YPL-SLAM: dynamic regions lose their epipolar outliers, potentially dynamic
                    // regions are judged whole by eq. 4
  mobility,         // lightweight substation vSLAM: points in masks of classes whose mobility
                    // exceeds the adaptive threshold m_th (eq. 1) are dropped
  combined,         // ours: masks of dynamic classes by eq. 1, potentially dynamic regions by
                    // the epipolar test and eq. 4 (see dynamic_feature_filter.hpp)
  ground_truth,     // evaluation aid: every keypoint on the sequence's own moving-object masks
                    // (masks.txt, see ground_truth_detections.hpp) is dropped
};

std::string_view to_string(DynamicStrategy strategy);
// Throws stillslam::Error listing the strategies for an unknown name.
DynamicStrategy parse_dynamic_strategy(std::string_view name);

struct EpipolarCheckSettings {
  // ε of the enhanced-YOLOv7 paper (empirical, no value printed) and the YPL-SLAM distance
  // threshold; 1 px as DS-SLAM, the epipolar test both build on.
  double threshold_px = 1.0;
  // F from the static candidates' correspondences (ORB-SLAM initializer RANSAC, sigma 1 px).
  solve::FundamentalSettings fundamental{};
  // Pyramidal Lucas-Kanade from the current keypoints back into the previous image. 15 px
  // (21 before) with 200 reference points (400) halved the stage's time on Bonn crowd at equal
  // accuracy (ATE 0.0203 -> 0.0215 m, dynaug walking precision / recall 0.873 / 0.968 ->
  // 0.874 / 0.968); the walking_halfsphere person points above epsilon went 61 % -> 57 %.
  int flow_window_px = 15;
  int flow_levels = 3;
  // The image the keypoints are followed back into: this many frames earlier. People move
  // little in 1/30 s, often less than epsilon. walking_halfsphere (dynamics_tests), person
  // points above epsilon / room points below it: consecutive frames 57 % / 97 %; gap 2 (the
  // second frame against the first) 77 % / 93 %; gap 3 over 7 pairs 83 % / 93 %.
  int frame_gap = 2;
  // A correspondence whose forward-backward round trip misses by more than this is unreliable
  // and is not measured.
  double max_round_trip_px = 1.0;
};

struct RegionStateSettings {
  // Eq. 4, T = 1 / (1 + exp(-(N_m + 1) / N_a)): a potentially dynamic region is moving when
  // T exceeds this. T lies in (0.5, 0.73] for N_m <= N_a; 0.65 means (N_m + 1) / N_a > 0.62,
  // most of the region's points off their epipolar lines. The paper sets the threshold per
  // application and prints none; 0.6 (40 %) flagged still chairs and books under motion blur.
  double moving_threshold = 0.65;
  int min_points = 5;  // fewer keypoints in the region: its state is unknown and it is kept
};

struct MobilitySettings {
  // Eq. 1: a point inside a mask is dynamic when the class mobility m > m_th; m_th starts at
  // 0.25 and rises by 0.1 while fewer than `min_static_points` static points remain; at 1 the
  // frame is left unfiltered.
  double initial_threshold = 0.25;
  double step = 0.1;
  int min_static_points = 80;
  // Eq. 3: the frame is dynamic when the share of its points that are dynamic under m_th = 0.5
  // exceeds 1 / N, i.e. more than one point.
  double dynamic_frame_threshold = 0.5;
};

struct DynamicsSettings {
  DynamicStrategy strategy = DynamicStrategy::combined;
  // After rejection, extract the features again with the moving objects masked out (and a
  // disc of this radius around every other rejected keypoint), so the frame spends its whole
  // feature budget on the still scene; 0 keeps the first extraction's survivors only.
  int reextract_radius_px = 8;
  // ... but only when at least this share of the keypoints was rejected: below it the
  // survivors are enough and a second extraction would only cost time.
  double reextract_min_share = 0.1;
  // A keypoint within this distance of a mask is inside it: ORB corners sit on a person's
  // outline, and depth edges a pixel or two off the colour edge. On dynaug walking, keypoint
  // recall against the ground-truth masks was 0.91 / 0.94 / 0.97 with 0 / 1 / 2 px, precision
  // 0.84 / 0.86 / 0.84.
  int mask_margin_px = 2;
  // Dynamics.maskMarginBehindSigmas: ... unless, with depth, the keypoint's reading lies this
  // many sigmas of the axial depth noise (camera/depth_noise.hpp) behind the mask's nearest
  // reading in the margin: a corner on the background side of the outline, which the still
  // scene keeps. 0 (the default) disables it; 3 is measured with the support plane in README.
  double margin_behind_sigmas = 0.0;
  // Dynamics.regionOwnPoints: combined judges a potentially dynamic region (eq. 4) by its own
  // keypoints only, leaving out those in a person's mask in front of it (see
  // dynamic_feature_filter.cpp); false (the default) counts them, as ypl does.
  bool region_own_points = false;
  // Dynamics.carriedMaskMaxAgeMs: in real-time mode, how old an earlier frame's detections may
  // be and still be carried to a frame the detector has not reached (warped, then re-cut from
  // this frame's depth: carried_detections.hpp); older ones are not used. carried_mask_study
  // on Bonn crowd (362 people; camera motion from the deterministic trajectory, predicted at
  // constant velocity), mean pixel IoU of the carried mask with the frame's own mask at
  // 33 / 200 / 400 / 600 / 700 / 733 / 1000 ms: 0.88 / 0.76 / 0.62 / 0.53 / 0.50 / 0.49 / 0.43
  // (warped without the re-cut 0.80 / 0.52 / 0.34 / 0.27 / 0.24 / 0.23 / 0.18; left where
  // they were 0.78 / 0.40 / 0.26 / 0.24 / 0.23 / 0.23 / 0.17). A mask is used while it shares
  // more with the person than it gets wrong (IoU >= 0.5): 700 ms, 21 frames at 30 Hz.
  double carried_max_age_ms = 700.0;
  // Dynamics.missedDetectionHoldMs: a person (an object of a dynamic class) detected in an
  // earlier frame that no detection of this frame overlaps is held, carried to this frame and
  // re-cut from its depth, for up to this long since the detector last saw it. The detector
  // loses people for a frame or a few where another person hides half of them or the image
  // border cuts them, while the person is still there; 0 (the default) disables it. With
  // 200 ms (6 frames at 30 Hz) the dynaug border composite (seed 0) lost precision: the held
  // people added 200-300 falsely rejected keypoints in the frames they were added to (the
  // person had moved on, or the frame's own detection overlapped him by less than the match).
  double missed_hold_ms = 0.0;
  // The folder whose masks.txt the ground_truth strategy reads: the run command sets it to the
  // dataset (not a settings key).
  std::filesystem::path ground_truth_folder;
  EpipolarCheckSettings epipolar;
  RegionStateSettings region_state;
  MobilitySettings mobility;
};

}  // namespace stillslam
