#include "stillslam/eval/keypoint_errors.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace stillslam {
namespace {

// One moving object's extent in the frame: how much of it the boxes cover, and where its
// lowest part is.
struct ObjectExtent {
  long pixels = 0;
  int top = 0;
  int bottom = -1;
  int feet_left = 0;
  int feet_right = -1;
  bool detected = false;
};

cv::Point pixel_of(const cv::Point2f& p, const cv::Mat& image) {
  return {std::clamp(static_cast<int>(std::lround(p.x)), 0, image.cols - 1),
          std::clamp(static_cast<int>(std::lround(p.y)), 0, image.rows - 1)};
}

std::array<ObjectExtent, 256> object_extents(const cv::Mat& truth,
                                             const std::vector<cv::Rect2f>& boxes) {
  std::array<ObjectExtent, 256> objects{};
  std::array<std::vector<long>, 256> covered{};
  for (int v = 0; v < truth.rows; ++v) {
    const auto* row = truth.ptr<unsigned char>(v);
    for (int u = 0; u < truth.cols; ++u) {
      if (row[u] == 0) {
        continue;
      }
      ObjectExtent& object = objects[row[u]];
      if (object.pixels++ == 0) {
        object.top = v;
        covered[row[u]].assign(boxes.size(), 0);
      }
      object.bottom = v;
      for (std::size_t b = 0; b < boxes.size(); ++b) {
        covered[row[u]][b] += boxes[b].contains(cv::Point2f(u, v)) ? 1 : 0;
      }
    }
  }
  for (std::size_t k = 1; k < objects.size(); ++k) {
    ObjectExtent& object = objects[k];
    if (object.pixels == 0) {
      continue;
    }
    // Detected: some box covers a quarter of what is visible of it.
    for (const long in_box : covered[k]) {
      object.detected = object.detected || 4 * in_box >= object.pixels;
    }
    const int height = object.bottom - object.top + 1;
    const int feet_top = object.bottom - static_cast<int>(KeypointErrors::kFeetShare * height);
    object.feet_left = truth.cols;
    for (int v = std::max(feet_top, 0); v <= object.bottom; ++v) {
      const auto* row = truth.ptr<unsigned char>(v);
      for (int u = 0; u < truth.cols; ++u) {
        if (row[u] == k) {
          object.feet_left = std::min(object.feet_left, u);
          object.feet_right = std::max(object.feet_right, u);
        }
      }
    }
  }
  return objects;
}

bool at_feet(cv::Point p, const std::array<ObjectExtent, 256>& objects) {
  constexpr int reach = KeypointErrors::kFeetReachPx;
  for (std::size_t k = 1; k < objects.size(); ++k) {
    const ObjectExtent& object = objects[k];
    if (object.pixels == 0) {
      continue;
    }
    const int height = object.bottom - object.top + 1;
    const int feet_top = object.bottom - static_cast<int>(KeypointErrors::kFeetShare * height);
    if (p.y >= feet_top && p.y <= object.bottom + reach && p.x >= object.feet_left - reach &&
        p.x <= object.feet_right + reach) {
      return true;
    }
  }
  return false;
}

}  // namespace

KeypointErrors& KeypointErrors::operator+=(const KeypointErrors& other) {
  at_feet += other.at_feet;
  rim_3px += other.rim_3px;
  rim_10px += other.rim_10px;
  rim_30px += other.rim_30px;
  farther += other.farther;
  undetected += other.undetected;
  outside_box += other.outside_box;
  outside_mask += other.outside_mask;
  judged_static += other.judged_static;
  inside_mask += other.inside_mask;
  return *this;
}

KeypointErrors explain_keypoint_errors(const cv::Mat& truth,
                                       const std::vector<cv::Point2f>& rejected,
                                       const std::vector<cv::Point2f>& kept,
                                       const RejectionRegions& regions) {
  KeypointErrors errors;
  if (truth.empty() || truth.type() != CV_8UC1) {
    return errors;
  }
  const std::array<ObjectExtent, 256> objects = object_extents(truth, regions.boxes);
  // Distance of every static pixel to the nearest moving-object pixel.
  cv::Mat distance;
  cv::distanceTransform(truth == 0, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  for (const cv::Point2f& keypoint : rejected) {
    const cv::Point p = pixel_of(keypoint, truth);
    if (truth.at<unsigned char>(p) != 0) {
      continue;
    }
    const float d = distance.at<float>(p);
    if (at_feet(p, objects)) {
      ++errors.at_feet;
    } else if (d <= 3.0F) {
      ++errors.rim_3px;
    } else if (d <= 10.0F) {
      ++errors.rim_10px;
    } else if (d <= 30.0F) {
      ++errors.rim_30px;
    } else {
      ++errors.farther;
    }
  }
  const bool has_mask = !regions.moving_mask.empty() && regions.moving_mask.size() == truth.size();
  std::vector<bool> moving_boxes(regions.boxes.size(), false);
  for (std::size_t b = 0; has_mask && b < regions.boxes.size(); ++b) {
    const cv::Rect box = cv::Rect(regions.boxes[b]) & cv::Rect(0, 0, truth.cols, truth.rows);
    moving_boxes[b] = !box.empty() && cv::countNonZero(regions.moving_mask(box)) > 0;
  }
  for (const cv::Point2f& keypoint : kept) {
    const cv::Point p = pixel_of(keypoint, truth);
    const unsigned char object = truth.at<unsigned char>(p);
    if (object == 0) {
      continue;
    }
    bool in_moving_box = false;
    bool in_still_box = false;
    for (std::size_t b = 0; b < regions.boxes.size(); ++b) {
      if (regions.boxes[b].contains(keypoint)) {
        const bool moving = b < moving_boxes.size() && moving_boxes[b];
        in_moving_box = in_moving_box || moving;
        in_still_box = in_still_box || !moving;
      }
    }
    if (!objects[object].detected) {
      ++errors.undetected;
    } else if (has_mask && regions.moving_mask.at<unsigned char>(p) != 0) {
      ++errors.inside_mask;
    } else if (in_moving_box) {
      ++errors.outside_mask;
    } else if (in_still_box) {
      ++errors.judged_static;
    } else {
      ++errors.outside_box;
    }
  }
  return errors;
}

}  // namespace stillslam
