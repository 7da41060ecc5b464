#pragma once
// Why a run's dynamic rejection went wrong where it did, counted against a sequence's
// ground-truth masks (dynaug's masks/: 0 = static, k = moving object k): the false positives by
// where they lie around the people, the misses by which step let them through. What a run
// writes beside its precision and recall, so a change to the masks can be aimed and checked.
#include <vector>

#include <opencv2/core.hpp>

namespace stillslam {

struct KeypointErrors {
  // Rejected keypoints off every moving object (false positives) ...
  long at_feet = 0;  // ... beside or below an object's lowest part: its bottom `kFeetShare`
                     // of rows and up to `kFeetReachPx` below (floor, table edge at the legs)
  // ... elsewhere, by their distance to the nearest moving-object pixel
  long rim_3px = 0;   // <= 3 px: the outline itself (ORB corners sit on it)
  long rim_10px = 0;  // <= 10 px
  long rim_30px = 0;  // <= 30 px
  long farther = 0;   // > 30 px: a wrong object or a stale mask
  // Kept keypoints on a moving object (misses) ...
  long undetected = 0;     // ... of an object no region's box overlaps (the detector missed it)
  long outside_box = 0;    // ... outside every box of a detected object (cut by its box)
  long outside_mask = 0;   // ... inside a moving region's box, outside the moving mask
  long judged_static = 0;  // ... inside only boxes with no moving mask in them (regions
                           // judged still: the epipolar test, eq. 1 abandoned)
  long inside_mask = 0;    // ... inside the moving mask (kept: no re-extraction, or abandoned)

  static constexpr double kFeetShare = 0.15;
  static constexpr int kFeetReachPx = 30;

  KeypointErrors& operator+=(const KeypointErrors& other);
};

// What a frame's rejection decided, as the run reports it (KeypointRejection): a moving region
// draws its mask (or its box) into the moving mask, so a box without any of it was judged
// still.
struct RejectionRegions {
  std::vector<cv::Rect2f> boxes;  // the regions' boxes
  cv::Mat moving_mask;            // CV_8U, 255 = rejected area (empty: nothing moving)
};

// `truth`: CV_8U ground-truth mask of the frame (object ids); `rejected` / `kept`: keypoints.
[[nodiscard]] KeypointErrors explain_keypoint_errors(const cv::Mat& truth,
                                                     const std::vector<cv::Point2f>& rejected,
                                                     const std::vector<cv::Point2f>& kept,
                                                     const RejectionRegions& regions);

}  // namespace stillslam
