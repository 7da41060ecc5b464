#include "stillslam/dynamics/dynamic_rejection.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "stillslam/features/feature_subset.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/stopwatch.hpp"

namespace stillslam {

DynamicRejection::DynamicRejection(DynamicRejectionSettings settings, PinholeCamera camera,
                                   std::unique_ptr<DetectionProvider> detections)
    : settings_(std::move(settings)),
      detections_(std::move(detections)),
      filter_(settings_.dynamics, camera),
      carrier_(camera, settings_.dynamics.carried_max_age_ms,
               [policy = settings_.policy](const Detection& detection) {
                 return policy.lookup(detection.class_name).category == MotionCategory::dynamic;
               }) {
  if (detections_ == nullptr && settings_.dynamics.strategy != DynamicStrategy::none) {
    throw Error("dynamic strategy '" + std::string(to_string(settings_.dynamics.strategy)) +
                "' needs an object detector");
  }
}

void DynamicRejection::submit(const RgbdFrame& image) {
  if (detections_ != nullptr) {
    detections_->submit({image.colour, image.depth, image.timestamp});
  }
}

void DynamicRejection::record_pose(double timestamp, const std::optional<SE3>& pose_cw) {
  poses_.record(timestamp, pose_cw);
}

std::vector<Detection> DynamicRejection::carried(const FrameDetections& found, double time,
                                                 const std::optional<SE3>& predicted_pose_cw,
                                                 cv::Size image_size) const {
  CarriedCameraMotion motion;
  if (predicted_pose_cw) {
    if (const std::optional<SE3> source = poses_.pose_at(found.newest.timestamp)) {
      motion.current_from_newest = *predicted_pose_cw * source->inverse();
    }
  }
  if (found.has_previous) {
    motion.newest_from_previous =
        poses_.motion_between(found.previous.timestamp, found.newest.timestamp);
  }
  return carrier_.carry(found, time, motion, image_size);
}

RejectionOutcome DynamicRejection::process(const RgbdFrame& image, OrbFeatures features,
                                           const FeatureExtraction& extract,
                                           const std::optional<SE3>& predicted_pose_cw) {
  RejectionOutcome outcome;
  if (settings_.dynamics.strategy == DynamicStrategy::none) {
    outcome.kept = std::move(features);
    return outcome;
  }
  Stopwatch clock;
  FrameDetections found = detections_->detections_for({image.colour, image.depth, image.timestamp});
  // Masks cut on this thread (inline detection) belong to the dynamics stage's time.
  outcome.detection_ms = clock.elapsed_ms() - found.masks_ms;
  outcome.detector_ms = found.detect_ms;
  outcome.detections_own_frame = found.own_frame;

  clock.restart();
  std::vector<Detection> detections;
  if (found.own_frame) {
    detections = std::move(found.newest.detections);
  } else {
    outcome.detections_expired = carrier_.expired(found.newest.timestamp, image.timestamp);
    detections = carried(found, image.timestamp, predicted_pose_cw, image.grey.size());
    recut_from_depth(detections, image.depth, image.grey.size(), settings_.masks);
  }
  outcome.regions = make_semantic_regions(std::move(detections), settings_.policy);
  outcome.classification = filter_.classify(image.grey, features, outcome.regions);
  const std::vector<bool>& dynamic = outcome.classification.dynamic;
  for (std::size_t i = 0; i < dynamic.size(); ++i) {
    if (dynamic[i]) {
      outcome.dynamic_pixels.push_back(features.keypoints[i].pt);
    }
  }
  outcome.semantics.dynamic_frame = outcome.classification.dynamic_frame;
  const bool reextract =
      !outcome.dynamic_pixels.empty() && settings_.dynamics.reextract_radius_px > 0 &&
      static_cast<double>(outcome.dynamic_pixels.size()) >=
          settings_.dynamics.reextract_min_share * static_cast<double>(dynamic.size());
  // The moving objects' image: the keyframe's record of a dynamic frame, and what the second
  // extraction must avoid.
  cv::Mat moving;
  if (outcome.semantics.dynamic_frame || reextract) {
    moving = dynamic_region_mask(outcome.regions, outcome.classification.region_moving,
                                 image.grey.size(), settings_.dynamics.mask_margin_px);
  }
  if (outcome.dynamic_pixels.empty()) {
    outcome.kept = std::move(features);
  } else if (reextract) {
    cv::Mat allowed = 255 - moving;
    for (const cv::Point2f& pixel : outcome.dynamic_pixels) {
      cv::circle(allowed, pixel, settings_.dynamics.reextract_radius_px, cv::Scalar(0), cv::FILLED);
    }
    outcome.kept = extract(allowed);
  } else {
    std::vector<bool> keep(dynamic.size());
    std::transform(dynamic.begin(), dynamic.end(), keep.begin(), [](bool d) { return !d; });
    outcome.kept = select_features(features, keep);
  }
  if (outcome.semantics.dynamic_frame) {
    outcome.semantics.dynamic_mask = std::move(moving);
  }
  outcome.dynamics_ms = clock.elapsed_ms() + found.masks_ms;
  return outcome;
}

std::unique_ptr<ObjectDetector> make_detector_for(const DynamicRejectionSettings& settings) {
  if (settings.dynamics.strategy == DynamicStrategy::none) {
    return nullptr;
  }
  return make_detector(settings.detector);
}

}  // namespace stillslam
