#pragma once
// Objects without a detector: the depth image cut into surfaces at occlusion edges (depth
// jumps) and creases (where one plane meets another, e.g. a person or a box standing on the
// floor), and every piece of object size proposed as a region of class "depth_segment". The
// class policies list that class as potentially dynamic, so YPL-SLAM's region-state test (its
// eq. 4 over the epipolar test) judges each piece whole: a box that stays put keeps its points,
// a thing that moves loses them, whatever it is. This is what runs on a machine without the
// detector models, and it also catches movers no COCO class names (a cart, a ball on a string).
//
// Creases are found without the intrinsics: on a plane seen by a pinhole camera the inverse
// depth is an affine function of the pixel, so its gradient divided by itself, g = ∇(1/d)·d,
// is constant across a plane and changes where two planes meet.
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/semantics/detection.hpp"

namespace stillslam {

inline constexpr const char* kDepthSegmentClass = "depth_segment";
// The Semantics.model name that selects these proposals instead of a network.
inline constexpr const char* kDepthSegmentsModel = "depth_segments";

struct DepthSegmentSettings {
  // Neighbours whose depths differ by more than this share of the nearer one lie on two
  // surfaces. Kinect-class noise is about 1 % at 3 m; a person a metre in front of a wall at
  // 3 m is a step of 33 %.
  double jump_relative = 0.04;
  // A crease: g (see above, in 1/px of the full image) differs by more than this between
  // pixels `crease_step_px` apart. The floor 2.5 m away seen from 1.2 m high has |g| of about
  // 0.004 / px at f = 525 px, an upright surface about 0: half of that separates them.
  double crease_relative_gradient = 0.002;
  int crease_step_px = 4;
  // A piece is an object when its area is this share of the image (smaller is noise or
  // texture on a surface, larger is a wall, the floor or a table top) and it does not reach
  // across the view from the left border to the right one (the floor, a wall, the ceiling).
  double min_area_share = 0.004;
  double max_area_share = 0.25;
  double min_depth_m = 0.2;  // readings outside [min, max] are no surface
  double max_depth_m = 8.0;
  int downscale = 2;  // segments at 1/downscale resolution (640x480: 320x240)
};

// The proposals of one depth image (CV_32F metres, 0 = no reading), class kDepthSegmentClass,
// score 1, with box-local masks; empty without depth. Largest first.
[[nodiscard]] std::vector<Detection> propose_depth_segments(const cv::Mat& depth,
                                                            const DepthSegmentSettings& settings);

}  // namespace stillslam
