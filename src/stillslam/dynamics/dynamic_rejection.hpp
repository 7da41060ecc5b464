#pragma once
// The dynamics stage of a frame: detect objects, give them instance masks, turn them into
// regions by the class policy, decide which keypoints are on moving objects, and hand tracking
// only the others. A thin orchestrator over the detector, the mask fusion and the filter.
#include <functional>
#include <memory>
#include <vector>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/dynamics/camera_motion_history.hpp"
#include "stillslam/dynamics/carried_detections.hpp"
#include "stillslam/dynamics/dynamic_feature_filter.hpp"
#include "stillslam/dynamics/dynamics_settings.hpp"
#include "stillslam/dynamics/semantic_regions.hpp"
#include "stillslam/features/orb_extractor.hpp"
#include "stillslam/io/rgbd_dataset.hpp"
#include "stillslam/map/frame.hpp"
#include "stillslam/semantics/class_policy.hpp"
#include "stillslam/semantics/detection_provider.hpp"
#include "stillslam/semantics/instance_masks.hpp"
#include "stillslam/semantics/object_detector.hpp"
#include "stillslam/semantics/portrait_mask_settings.hpp"

namespace stillslam {

struct DynamicRejectionSettings {
  DetectorSettings detector;
  ClassPolicy policy = ClassPolicy::ypl();
  InstanceMaskSettings masks;
  PortraitMaskSettings portrait;  // people's masks on frames without depth
  DynamicsSettings dynamics;
};

struct RejectionOutcome {
  OrbFeatures kept;                         // the features tracking may use
  std::vector<cv::Point2f> dynamic_pixels;  // the rejected keypoints (distorted pixels)
  std::vector<SemanticRegion> regions;
  DynamicClassification classification;
  FrameSemantics semantics;
  double detection_ms = 0.0;  // what tracking spent waiting for detections (inline: the network)
  double detector_ms = 0.0;   // the network's time on the frame it saw (0 when carried forward)
  bool detections_own_frame = true;
  bool detections_expired = false;  // carried detections too old to use: none were
  double dynamics_ms = 0.0;
};

class DynamicRejection {
 public:
  // `detections` may be null only with strategy none.
  DynamicRejection(DynamicRejectionSettings settings, PinholeCamera camera,
                   std::unique_ptr<DetectionProvider> detections);

  // Extracts features from the frame's grey image; 0 in the mask = no keypoint there.
  using FeatureExtraction = std::function<OrbFeatures(const cv::Mat& mask)>;

  // Hands the frame to the detector before its features are extracted, so that (in real-time
  // mode) the network runs meanwhile. Optional: process() submits a frame that was not.
  void submit(const RgbdFrame& image);

  // Frames must come in order (the epipolar test compares consecutive frames). `features` come
  // from `extract` without a mask; `extract` is called again when keypoints were rejected (see
  // DynamicsSettings::reextract_radius_px). `predicted_pose_cw`: the tracker's constant-velocity
  // prediction of this frame's pose, which carries an earlier frame's detections to this one.
  RejectionOutcome process(const RgbdFrame& image, OrbFeatures features,
                           const FeatureExtraction& extract,
                           const std::optional<SE3>& predicted_pose_cw = std::nullopt);

  // After tracking the frame: its pose (nullopt when lost), for carrying its detections later.
  void record_pose(double timestamp, const std::optional<SE3>& pose_cw);

 private:
  // found's newest detections carried to `time` and re-cut from `depth`.
  [[nodiscard]] std::vector<Detection> carried(const FrameDetections& found, double time,
                                               const std::optional<SE3>& predicted_pose_cw,
                                               const cv::Mat& depth, cv::Size image_size) const;

  // Adds to this frame's own `detections` the people it lost (DetectionCarrier::missed)
  // and remembers them all for the next frame.
  void hold_missed(std::vector<Detection>& detections, const RgbdFrame& image,
                   const std::optional<SE3>& predicted_pose_cw);

  DynamicRejectionSettings settings_;
  std::unique_ptr<DetectionProvider> detections_;
  DynamicFeatureFilter filter_;
  DetectionCarrier carrier_;
  CameraMotionHistory poses_;
  DetectedFrame recent_;             // the last own-frame detections, held ones included
  std::vector<double> recent_seen_;  // per detection of recent_: when the detector saw it
};

// The detector the settings name when the strategy needs one, else null: the network with its
// instance masks (and the portrait segmenter settings.portrait asks for), or with
// Semantics.model=depth_segments the depth proposals.
[[nodiscard]] std::unique_ptr<FrameObjectDetector> make_detector_for(
    const DynamicRejectionSettings& settings);

}  // namespace stillslam
