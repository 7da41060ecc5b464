#pragma once
// Instance masks for box-only detectors. For RGB-D a box holds the object and whatever lies
// behind it; the object is the box's dominant near depth layer (the lightweight substation
// paper's segmentation role, taken here by depth). Then the paper's eq. 4 decides per object
// whether the segmentation or the plain box is the better mask. Without depth (RGB only) a
// person's mask can come from a portrait segmenter (SINet) on the box crop instead.
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/semantics/depth_segments.hpp"
#include "stillslam/semantics/detection.hpp"
#include "stillslam/semantics/mask_growth.hpp"
#include "stillslam/semantics/support_plane.hpp"

namespace stillslam {

// The class of a hidden layer (see HiddenLayerSettings): no COCO class. What it is, a second
// person or furniture behind the first, the masks cannot tell, so the class policy makes it
// potentially dynamic and the epipolar test (eq. 4) judges its region.
inline constexpr const char* kHiddenLayerClass = "hidden_layer";

// A person's box may hold a second object behind the first depth layer: another person the
// first one half hides (the detector gave both one box), or a person behind a chair. When the
// box's readings behind the first layer's band have a strong layer of their own with more of
// the box behind it still (so it is not the background), and that layer's mask spans
// min_height of the box's height and min_area of its area, it becomes a detection of its own
// (class kHiddenLayerClass). Measured on the dynaug hard-people composites (deterministic, README,
// issue 17): close seed 0 / 1 ATE 0.053 / 0.095 -> 0.030 / 0.026 m, recall 0.858 -> 0.884 / 0.887,
// precision 0.852 -> 0.847 / 0.846; crossing, walking and border within 0.003 m and 0.005 of
// precision; Bonn crowd 0.0228 -> 0.0220 m. Taken into the person's own mask instead (every such
// layer rejected as his), walking's precision fell 0.851 -> 0.815: a cupboard behind him.
struct HiddenLayerSettings {
  bool enabled = true;         // Semantics.maskHiddenLayers
  double min_height = 0.4;     // of the box's height, spanned by the layer's mask
  double min_area = 0.1;       // of the box's area, covered by the layer's mask
  double behind_share = 0.05;  // of the box's area, farther than the layer's band
};

struct DepthMaskSettings {
  // Depths of the central part of the box (this fraction of its width and height) vote for the
  // object's layer: an object fills the middle of its own box.
  double core_fraction = 0.5;
  double bin_m = 0.05;  // histogram bin of the vote
  // The layer is the nearest histogram peak holding at least this share of the highest one:
  // the detected object occludes what is behind it, so among strong layers it is in front.
  double peak_share = 0.3;
  // Pixels from this much in front of the layer to this much behind it are the object (a
  // person is about half a metre deep, arms reaching forward included).
  double front_m = 0.4;
  double back_m = 0.4;
  // (Around a ramp z(v) fitted along the rows: a person seen from above spans more depth than
  // their own thickness, the feet nearer than the head.)
  // > 0: two neighbouring pixels are one surface when their depths differ by less than this
  // share of the depth (through pixels without depth: of the last depth read before them),
  // and the object is what its core reaches over one surface: a person's outline against what
  // lies behind is a step of tens of centimetres even inside the depth band (a counter 0.3 m
  // behind him); Kinect-class noise is about 1 % at 3 m. 0 (the default): the object is what
  // its core reaches inside the band (8-connected). 0.03 did not raise the keypoint precision
  // on the dynaug hard-people composites (see MaskGrowthSettings and README).
  double surface_step_relative = 0.0;
  int min_core_pixels = 30;  // fewer valid core depths: no mask (eq. 4 then keeps the box)
  int close_radius_px = 4;   // closes depth holes inside the silhouette (Kinect edge dropouts)
  // Floor beside the feet: in the lowest floor_rows_fraction of the box, a pixel whose depth
  // changes over +-floor_slope_rows rows by more than floor_slope_relative of its depth beyond
  // the object's own ramp is floor, not object. 0 rows disables it. Measured on dynaug walking
  // (keypoint precision / recall): off 0.842 / 0.971, 0.02 -> 0.850 / 0.968, 0.015 -> 0.852 /
  // 0.967; walking_xyz seated man's mask IoU 0.765 -> 0.794 (his sprite, chair included).
  double floor_rows_fraction = 0.3;
  int floor_slope_rows = 3;
  double floor_slope_relative = 0.015;
  // In the same rows an upright object reaches the floor in vertical structures (legs, a bin's
  // side). What a vertical opening of floor_min_vertical_run of the box height removes there is
  // dropped where one piece of it is wider than floor_strip_min_width of the box: floor, a rug,
  // a chair's base at the feet's depth; a foot stepping forward is narrower. 0 disables it.
  // walking_xyz seated man's mask IoU 0.794 -> 0.835 (person-only fixture); dynaug walking
  // keypoint precision / recall 0.852 / 0.967 -> 0.874 / 0.968 (without the width test, the
  // opening alone: 0.900 / 0.938, and Bonn crowd's ATE 0.021 -> 0.037 m).
  double floor_min_vertical_run = 0.06;
  double floor_strip_min_width = 0.4;
  // Before both: the plane the object stands on, fitted in the same rows, is not the object
  // (support_plane.hpp), wherever in the box it shows.
  SupportPlaneSettings support;
  HiddenLayerSettings hidden;  // a second object behind a person's layer, in his box
};

struct MaskFusionSettings {
  // Eq. 4: keep the segmentation when s_o = area(seg) / area(box) exceeds t_o.
  double min_area_ratio = 0.25;
};

struct InstanceMaskSettings {
  bool depth_masks = true;  // segment box-only detections from depth (RGB-D)
  DepthMaskSettings depth;
  MaskFusionSettings fusion;
  MaskGrowthSettings growth;      // depth-layer masks past their boxes (after eq. 4)
  DepthSegmentSettings segments;  // the objects themselves with Semantics.model=depth_segments
};

// Box-local CV_8U mask (255 = object) of the dominant near depth layer inside `roi` of `depth`
// (CV_32F metres, 0 = no reading), or an empty Mat when the box has too little depth.
// `claimed` (optional, CV_8U image-sized): pixels already explained by nearer objects, which
// do not vote for this object's layer.
[[nodiscard]] cv::Mat segment_depth_layer(const cv::Mat& depth, const cv::Rect& roi,
                                          const DepthMaskSettings& settings,
                                          const cv::Mat& claimed = {});

// Eq. 4 of the lightweight substation vSLAM: obj_mask = seg_mask when s_o > t_o, else the box
// (an empty mask: covers() then answers by the box). `segmentation` is box-local over
// pixel_rect(detection.box, image_size).
void fuse_instance_mask(Detection& detection, cv::Mat segmentation, cv::Size image_size,
                        const MaskFusionSettings& settings);

class PortraitSegmenter;

// The third mask source, for RGB-only frames: the portrait segmenter run on each person's box
// in the colour frame the detections came from. Unset (the default) leaves such people with
// their boxes.
struct PortraitMasks {
  PortraitSegmenter* segmenter = nullptr;  // not owned
  cv::Mat bgr;                             // the detections' frame, CV_8UC3 (or CV_8UC1 grey)
};

// Gives every detection its fused mask, from the first source that applies: the model's own
// mask when it has one; otherwise, when enabled and depth is given, the depth layer; otherwise,
// for people when `portrait` has a segmenter, the portrait mask. Each goes through eq. 4; a
// depth layer it keeps then grows past the box (mask_growth.hpp), the box with it.
// Depth layers are segmented near to far so an object half hidden behind another gets its own
// layer. A person's box with a hidden layer behind his (HiddenLayerSettings) adds a detection
// of class kHiddenLayerClass at the end of `detections`.
void attach_instance_masks(std::vector<Detection>& detections, const cv::Mat& depth,
                           cv::Size image_size, const InstanceMaskSettings& settings,
                           const PortraitMasks& portrait = {});

}  // namespace stillslam
