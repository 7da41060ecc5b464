#pragma once
// An earlier frame's detections carried to the current frame, when the detector is behind
// (real-time mode). Each object is taken as a plane facing the camera at its depth (the median
// depth of its instance mask), so the camera motion since the detector's frame moves its box
// and mask by that plane's homography; an object that moves by itself (a person) also goes on
// moving in the image as it did between the last two detections, less what the camera's motion
// explains of that (its box then spans both places: the extrapolation is a guess). The dynamics
// stage then cuts the mask again from the current depth inside the carried box
// (recut_from_depth). A detection older than the expiry age is not used at all: a stale mask
// rejects the still scene the person has left and misses where they went.
//
// Measured in real time on Bonn crowd with the detector 4-14 frames behind (a loaded machine):
// ATE 0.020 m with the own motion spanned and the re-cut, 0.16 m when the box was moved by the
// extrapolated own motion alone (the re-cut then found the wall behind the person), 0.031 m
// with the warped masks not re-cut.
#include <functional>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/semantics/detection.hpp"
#include "stillslam/semantics/detection_provider.hpp"
#include "stillslam/semantics/instance_masks.hpp"

namespace stillslam {

// Homography induced by the plane z = depth of the earlier camera (normal n = (0, 0, 1)):
// H = K (R + t n^T / depth) K^-1 for later_from_earlier = (R, t) (Hartley & Zisserman,
// Multiple View Geometry, eq. 13.2). Without a depth, the plane at infinity: K R K^-1.
// The lens distortion is left out: a few pixels at the image corners, under the mask margin.
[[nodiscard]] cv::Matx33d plane_homography(const PinholeCamera& camera,
                                           const SE3& later_from_earlier,
                                           std::optional<float> depth);

// What the camera did, from the tracker: the motion from the newest detection's frame to the
// current one (its constant-velocity prediction), and between the two detections' frames.
struct CarriedCameraMotion {
  std::optional<SE3> current_from_newest;
  std::optional<SE3> newest_from_previous;
};

// Carried detections re-cut from the current frame's depth: each warped box, widened by
// `widen_share` of its size on every side (what the prediction may miss), gets its mask from
// the current depth layer as a frame's own detection does (instance_masks.hpp); a box whose
// depth gives no mask keeps the warped one. The warp puts the box on the object, the current
// depth gives its present outline (an arm that moved, a person turning).
void recut_from_depth(std::vector<Detection>& carried, const cv::Mat& depth, cv::Size image_size,
                      const InstanceMaskSettings& masks, double widen_share = 0.05);

class DetectionCarrier {
 public:
  // `moves_by_itself`: whether the detection's class moves on its own (its own image motion
  // is extrapolated); other objects move with the camera only.
  DetectionCarrier(PinholeCamera camera, double max_age_ms,
                   std::function<bool(const Detection&)> moves_by_itself);

  // The newest detections of `found` (not its own frame) moved to `time`; none once they are
  // older than the expiry age. Without the camera motion, the objects' whole image motion
  // between the last two detections is extrapolated instead.
  [[nodiscard]] std::vector<Detection> carry(const FrameDetections& found, double time,
                                             const CarriedCameraMotion& motion,
                                             cv::Size image_size) const;

  // carry() followed by recut_from_depth(), without warping the masks that the re-cut
  // replaces: a mask is warped only for a box whose current depth gives none. The same
  // detections as the two calls, at a fraction of the cost (the real-time path of every frame
  // the detector has not reached).
  [[nodiscard]] std::vector<Detection> carry_recut(const FrameDetections& found, double time,
                                                   const CarriedCameraMotion& motion,
                                                   cv::Size image_size, const cv::Mat& depth,
                                                   const InstanceMaskSettings& masks) const;

  [[nodiscard]] bool expired(double source_time, double time) const;

  // The objects that move by themselves among `earlier`'s detections which none of `current`
  // (the present frame's own detections) overlaps once the camera motion `current_from_earlier`
  // has moved them (as carry() does, without an own motion): a person the detector lost in
  // this frame, behind another person or half out of the view. `source` is the index in
  // `earlier.detections`.
  struct Missed {
    Detection detection;
    std::size_t source = 0;
  };
  [[nodiscard]] std::vector<Missed> missed(const DetectedFrame& earlier,
                                           const std::vector<Detection>& current,
                                           const std::optional<SE3>& current_from_earlier,
                                           cv::Size image_size) const;

 private:
  struct Motions {
    SE3 current_from_newest;
    SE3 newest_from_previous;
    double interval = 0.0;  // seconds between the previous and the newest detections
  };
  static Motions motions_of(const FrameDetections& found, const CarriedCameraMotion& motion);
  // found.newest's detections carried to `time` (their masks warped too when `with_mask`):
  // those still in the image, none once expired; `sources` gets each one's index in
  // found.newest.detections.
  [[nodiscard]] std::vector<Detection> carry_each(const FrameDetections& found, double time,
                                                  const CarriedCameraMotion& motion,
                                                  cv::Size image_size, bool with_mask,
                                                  std::vector<std::size_t>& sources) const;
  // found.newest.detections[i] carried to `time`; its mask warped too when `with_mask`.
  [[nodiscard]] Detection carry_one(const FrameDetections& found, std::size_t i, double time,
                                    const Motions& motions, cv::Size image_size,
                                    bool with_mask) const;

  PinholeCamera camera_;
  double max_age_ms_;
  std::function<bool(const Detection&)> moves_by_itself_;
};

}  // namespace stillslam
