#pragma once
// A frame's detections as regions of the image with a motion category and a mobility (YPL-SLAM
// §3.2 region division; the lightweight paper's mobility values), from the class policy.
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/semantics/class_policy.hpp"
#include "stillslam/semantics/detection.hpp"

namespace stillslam {

struct SemanticRegion {
  Detection detection;  // box and fused instance mask (empty mask = the box)
  ClassMotion motion;

  [[nodiscard]] bool in_box(cv::Point2f pixel) const { return detection.box.contains(pixel); }
  [[nodiscard]] bool in_mask(cv::Point2f pixel) const { return covers(detection, pixel); }
  // Inside the mask or within `margin` pixels of it (sampled on a circle of that radius).
  [[nodiscard]] bool near_mask(cv::Point2f pixel, int margin) const;
  // Whether `pixel`'s reading in `depth` (CV_32F metres, 0 = none) lies more than `sigmas`
  // of the axial depth noise behind the nearest reading of the mask within `margin` pixels:
  // a corner on the background side of the outline. False without a reading to compare.
  [[nodiscard]] bool behind_mask(cv::Point2f pixel, int margin, const cv::Mat& depth,
                                 double sigmas) const;
  [[nodiscard]] bool is_movable() const {
    return motion.category == MotionCategory::dynamic ||
           motion.category == MotionCategory::potentially_dynamic;
  }
};

// One region per detection the policy lists (unlisted classes are background).
[[nodiscard]] std::vector<SemanticRegion> make_semantic_regions(std::vector<Detection> detections,
                                                                const ClassPolicy& policy);

// CV_8U image of `size`, 255 where a region of a dynamic class (or a potentially dynamic one in
// `moving`) has its mask: what a keyframe keeps of its frame's semantics.
// `margin` grows each mask by that many pixels (see SemanticRegion::near_mask).
[[nodiscard]] cv::Mat dynamic_region_mask(const std::vector<SemanticRegion>& regions,
                                          const std::vector<bool>& moving, cv::Size size,
                                          int margin = 0);

}  // namespace stillslam
