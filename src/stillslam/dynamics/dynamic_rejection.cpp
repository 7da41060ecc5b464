#include "stillslam/dynamics/dynamic_rejection.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "stillslam/dynamics/ground_truth_detections.hpp"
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
                                                 const cv::Mat& depth, cv::Size image_size) const {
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
  return carrier_.carry_recut(found, time, motion, image_size, depth, settings_.masks);
}

void DynamicRejection::hold_missed(std::vector<Detection>& detections, const RgbdFrame& image,
                                   const std::optional<SE3>& predicted_pose_cw) {
  const double hold_ms = settings_.dynamics.missed_hold_ms;
  if (hold_ms <= 0.0) {
    return;
  }
  std::vector<double> seen(detections.size(), image.timestamp);
  if (!recent_.detections.empty()) {
    DetectedFrame young{{}, recent_.timestamp, recent_.depth, {}};
    std::vector<double> young_seen;
    for (std::size_t i = 0; i < recent_.detections.size(); ++i) {
      if ((image.timestamp - recent_seen_[i]) * 1000.0 <= hold_ms) {
        young.detections.push_back(recent_.detections[i]);
        young_seen.push_back(recent_seen_[i]);
      }
    }
    std::optional<SE3> current_from_recent;
    if (predicted_pose_cw) {
      if (const std::optional<SE3> source = poses_.pose_at(recent_.timestamp)) {
        current_from_recent = *predicted_pose_cw * source->inverse();
      }
    }
    const std::vector<DetectionCarrier::Missed> lost =
        carrier_.missed(young, detections, current_from_recent, image.grey.size());
    std::vector<Detection> held;
    held.reserve(lost.size());
    for (const DetectionCarrier::Missed& missed : lost) {
      held.push_back(missed.detection);
    }
    recut_from_depth(held, image.depth, image.grey.size(), settings_.masks);
    for (std::size_t k = 0; k < held.size(); ++k) {
      detections.push_back(std::move(held[k]));
      seen.push_back(young_seen[lost[k].source]);
    }
  }
  recent_ = {detections, image.timestamp, image.depth, {}};
  recent_seen_ = std::move(seen);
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
    hold_missed(detections, image, predicted_pose_cw);
  } else {
    outcome.detections_expired = carrier_.expired(found.newest.timestamp, image.timestamp);
    detections = carried(found, image.timestamp, predicted_pose_cw, image.depth, image.grey.size());
  }
  outcome.regions = make_semantic_regions(std::move(detections), settings_.policy);
  outcome.classification = filter_.classify(image.grey, features, outcome.regions, image.depth);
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

std::unique_ptr<FrameObjectDetector> make_detector_for(const DynamicRejectionSettings& settings) {
  if (settings.dynamics.strategy == DynamicStrategy::none) {
    return nullptr;
  }
  if (settings.dynamics.strategy == DynamicStrategy::ground_truth) {
    return std::make_unique<GroundTruthMaskDetector>(settings.dynamics.ground_truth_folder);
  }
  if (settings.detector.model == kDepthSegmentsModel) {
    return std::make_unique<DepthSegmentDetector>(settings.masks.segments);
  }
  return std::make_unique<MaskedDetector>(make_detector(settings.detector), settings.masks,
                                          make_portrait_segmenter(settings.portrait));
}

}  // namespace stillslam
