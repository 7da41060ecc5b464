#pragma once
// Parameters of tracking, with ORB-SLAM2's values as defaults.
#include "stillslam/features/line_settings.hpp"
#include "stillslam/features/orb_matcher.hpp"
#include "stillslam/optimize/pose_optimizer.hpp"
#include "stillslam/tracking/frame_builder.hpp"
#include "stillslam/tracking/monocular_initializer_settings.hpp"

namespace stillslam {

struct KeyframePolicySettings {
  int min_frames = 0;            // frames after a keyframe before another may be inserted
  int max_frames = 30;           // = fps: a keyframe at least once a second when mapping idles
  double tracked_ratio = 0.75;   // ORB-SLAM2 thRefRatio (RGB-D): insert when tracking < 75 %
                                 // of the reference keyframe's landmarks ...
  int min_tracked_close = 100;   // ... or when fewer than this many close points are tracked
  int min_untracked_close = 70;  // ... while this many close points could be created
  int min_inliers = 15;          // never insert with fewer inliers
};

// RGB-D and stereo initialisation (tracking/map_initializer): the first frame with enough
// depth-backed structure starts the map.
struct DepthInitializerSettings {
  int min_points = 500;  // ORB-SLAM2's StereoInitialization: depth keypoints
  // With Lines.enabled=1, a segment whose 3-D line was fitted to the depth along it (both
  // endpoints on it) counts as this many points towards min_points. By the pose constraints of
  // the depth-backed initial map: a 3-D point matched again fixes 3 of the pose's 6 degrees of
  // freedom, a 3-D line 4 (every motion but sliding along it and turning about it), so a line
  // counts as 4/3 of a point. 0 = lines never count.
  double points_per_line = 4.0 / 3.0;
};

struct TrackingSettings {
  DepthSamplingSettings depth;
  StereoMatcherSettings stereo;  // Stereo.* (stereo rigs)
  OrbMatcherSettings matcher;
  PoseOptimizerSettings pose;
  KeyframePolicySettings keyframes;
  LineSettings lines;  // Lines.*: extraction, matching and weights of line landmarks
  DepthInitializerSettings depth_initializer;          // RGB-D / stereo map start
  MonocularInitializerSettings monocular_initializer;  // Initializer.* (monocular rigs)
  float last_frame_radius = 7.0F;  // projection search radius from the last frame (RGB-D: 7)
  float local_map_radius = 1.0F;   // ... from the local map (3 just after relocalisation)
  int min_motion_matches = 20;     // below this the motion-model search is retried wider
  int min_pose_inliers = 10;       // a pose with fewer inliers is a failure
  int min_local_map_inliers = 30;  // ORB-SLAM2: 30 (50 right after a relocalisation)
  int max_local_keyframes = 80;
  int close_points_per_keyframe = 100;   // nearest depth points turned into landmarks per keyframe
  int relocalisation_recent_frames = 0;  // frames after relocalisation needing 50 inliers (= fps)
  // Consecutive frames further apart than this (s) mean missing frames: the motion in between is
  // unknown, so the next frame is relocalised rather than tracked from the last pose (ORB-SLAM3
  // also treats a timestamp jump of over 1 s as a break).
  double max_frame_gap_s = 1.0;
};

// ORB-SLAM2's monocular values where they differ from RGB-D/stereo: a wider search from the last
// frame (the motion model predicts worse without depth) and a keyframe as soon as tracking
// sees under 90 % of the reference keyframe's landmarks (thRefRatio).
inline TrackingSettings with_monocular_defaults(TrackingSettings settings) {
  settings.last_frame_radius = 15.0F;
  settings.keyframes.tracked_ratio = 0.9;
  return settings;
}

}  // namespace stillslam
