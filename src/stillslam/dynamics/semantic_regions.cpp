#include "stillslam/dynamics/semantic_regions.hpp"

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

cv::Mat dynamic_region_mask(const std::vector<SemanticRegion>& regions,
                            const std::vector<bool>& moving, cv::Size size) {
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
  return mask;
}

}  // namespace stillslam
