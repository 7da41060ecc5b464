#include "stillslam/dynamics/semantic_regions.hpp"

#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "stillslam/camera/depth_noise.hpp"

namespace stillslam {

std::vector<SemanticRegion> make_semantic_regions(std::vector<Detection> detections,
                                                  const ClassPolicy& policy) {
  std::vector<SemanticRegion> regions;
  regions.reserve(detections.size());
  for (Detection& detection : detections) {
    const ClassMotion motion = policy.lookup(detection.class_name);
    if (motion.category == MotionCategory::unlisted) {
      continue;
    }
    regions.push_back({std::move(detection), motion});
  }
  return regions;
}

bool SemanticRegion::behind_mask(cv::Point2f pixel, int margin, const cv::Mat& depth,
                                 double sigmas) const {
  if (sigmas <= 0.0 || depth.type() != CV_32FC1 || !detection.has_mask()) {
    return false;
  }
  const cv::Point at(static_cast<int>(std::lround(pixel.x)),
                     static_cast<int>(std::lround(pixel.y)));
  const cv::Rect image(0, 0, depth.cols, depth.rows);
  if (!image.contains(at)) {
    return false;
  }
  const float z = depth.at<float>(at);
  if (!(z > 0.0F)) {
    return false;
  }
  float nearest = 0.0F;
  const cv::Rect window =
      cv::Rect(at.x - margin, at.y - margin, 2 * margin + 1, 2 * margin + 1) & image;
  for (int v = window.y; v < window.y + window.height; ++v) {
    const float* row = depth.ptr<float>(v);
    for (int u = window.x; u < window.x + window.width; ++u) {
      if (row[u] > 0.0F && (nearest == 0.0F || row[u] < nearest) &&
          covers(detection, cv::Point2f(static_cast<float>(u), static_cast<float>(v)))) {
        nearest = row[u];
      }
    }
  }
  return nearest > 0.0F && z - nearest > sigmas * axial_depth_sigma(nearest);
}

bool SemanticRegion::near_mask(cv::Point2f pixel, int margin) const {
  if (in_mask(pixel)) {
    return true;
  }
  if (margin <= 0 || !detection.has_mask()) {
    return false;
  }
  // Eight directions at the margin's radius and half of it.
  constexpr float kDiagonal = 0.7071F;
  const std::array<cv::Point2f, 8> directions{{{1, 0},
                                               {-1, 0},
                                               {0, 1},
                                               {0, -1},
                                               {kDiagonal, kDiagonal},
                                               {-kDiagonal, kDiagonal},
                                               {kDiagonal, -kDiagonal},
                                               {-kDiagonal, -kDiagonal}}};
  for (const float radius : {static_cast<float>(margin), 0.5F * static_cast<float>(margin)}) {
    for (const cv::Point2f& direction : directions) {
      if (in_mask(pixel + radius * direction)) {
        return true;
      }
    }
  }
  return false;
}

cv::Mat dynamic_region_mask(const std::vector<SemanticRegion>& regions,
                            const std::vector<bool>& moving, cv::Size size, int margin) {
  cv::Mat mask(size, CV_8U, cv::Scalar(0));
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const SemanticRegion& region = regions[r];
    const bool dynamic =
        region.motion.category == MotionCategory::dynamic || (r < moving.size() && moving[r]);
    const cv::Rect roi = pixel_rect(region.detection.box, size);
    if (!dynamic || roi.empty()) {
      continue;
    }
    if (region.detection.has_mask() && region.detection.mask.size() == roi.size()) {
      mask(roi).setTo(255, region.detection.mask);
    } else {
      mask(roi).setTo(255);
    }
  }
  if (margin > 0) {
    const int diameter = 2 * margin + 1;
    cv::dilate(mask, mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, {diameter, diameter}));
  }
  return mask;
}

}  // namespace stillslam
