#include "stillslam/dynamics/carried_detections.hpp"

#include <Eigen/Core>

#include "stillslam/semantics/mask_warp.hpp"

namespace stillslam {
namespace {

// The same object overlaps itself between nearby frames once the camera's motion is undone.
constexpr float kSameObjectOverlap = 0.3F;

cv::Point2d apply(const cv::Matx33d& homography, cv::Point2d pixel) {
  const cv::Vec3d moved = homography * cv::Vec3d(pixel.x, pixel.y, 1.0);
  return {moved[0] / moved[2], moved[1] / moved[2]};
}

cv::Point2d centre_of(const cv::Rect2f& box) {
  return {box.x + box.width / 2.0, box.y + box.height / 2.0};
}

// The detection without its mask: what warping needs when only the box is wanted.
Detection box_only(const Detection& detection) {
  Detection box = detection;
  box.mask.release();
  return box;
}

// The detection of the same object in `previous`, seen through `newest_from_previous`.
const Detection* same_object(const Detection& detection, const std::vector<Detection>& previous,
                             const cv::Matx33d& newest_from_previous, cv::Size image_size) {
  const Detection* match = nullptr;
  float best = kSameObjectOverlap;
  for (const Detection& candidate : previous) {
    if (candidate.class_id != detection.class_id) {
      continue;
    }
    const float overlap = intersection_over_union(
        warp_detection(box_only(candidate), newest_from_previous, image_size).box, detection.box);
    if (overlap > best) {
      best = overlap;
      match = &candidate;
    }
  }
  return match;
}

// `detection` with its box grown to hold `other` too, its mask kept where it was.
Detection span_both(Detection detection, const cv::Rect2f& other, cv::Size image_size) {
  if (other.empty()) {
    return detection;
  }
  detection.box |= other;
  const cv::Rect roi = pixel_rect(detection.box, image_size);
  if (detection.has_mask()) {
    cv::Mat mask(roi.size(), CV_8U, cv::Scalar(0));
    detection.mask.copyTo(mask(detection.mask_roi - roi.tl()));
    detection.mask = mask;
  }
  detection.mask_roi = roi;
  return detection;
}

}  // namespace

cv::Matx33d plane_homography(const PinholeCamera& camera, const SE3& later_from_earlier,
                             std::optional<float> depth) {
  const Eigen::Matrix3d k = camera.intrinsic_matrix_eigen();
  Eigen::Matrix3d h = later_from_earlier.rotation_matrix();
  if (depth && *depth > 0.0F) {
    h += later_from_earlier.translation() * Eigen::RowVector3d(0.0, 0.0, 1.0 / *depth);
  }
  const Eigen::Matrix3d pixels = k * h * k.inverse();
  cv::Matx33d result;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      result(r, c) = pixels(r, c);
    }
  }
  return result;
}

void recut_from_depth(std::vector<Detection>& carried, const cv::Mat& depth, cv::Size image_size,
                      const InstanceMaskSettings& masks, double widen_share) {
  if (!masks.depth_masks || depth.empty()) {
    return;
  }
  std::vector<Detection> recut = carried;
  for (Detection& detection : recut) {
    const auto grow_x = static_cast<float>(widen_share) * detection.box.width;
    const auto grow_y = static_cast<float>(widen_share) * detection.box.height;
    const cv::Rect2f widened(detection.box.x - grow_x, detection.box.y - grow_y,
                             detection.box.width + 2 * grow_x, detection.box.height + 2 * grow_y);
    detection.box = widened & cv::Rect2f(0.0F, 0.0F, static_cast<float>(image_size.width),
                                         static_cast<float>(image_size.height));
    detection.mask.release();
  }
  // A layer hidden behind a person is carried as a detection of its own and re-cut here: a new
  // search would only find it again, and its detection would not be kept.
  InstanceMaskSettings recut_masks = masks;
  recut_masks.depth.hidden.enabled = false;
  attach_instance_masks(recut, depth, image_size, recut_masks);
  for (std::size_t i = 0; i < carried.size(); ++i) {
    if (recut[i].has_mask()) {
      carried[i] = std::move(recut[i]);
    }
  }
}

DetectionCarrier::DetectionCarrier(PinholeCamera camera, double max_age_ms,
                                   std::function<bool(const Detection&)> moves_by_itself)
    : camera_(std::move(camera)),
      max_age_ms_(max_age_ms),
      moves_by_itself_(std::move(moves_by_itself)) {}

bool DetectionCarrier::expired(double source_time, double time) const {
  return (time - source_time) * 1000.0 > max_age_ms_;
}

DetectionCarrier::Motions DetectionCarrier::motions_of(const FrameDetections& found,
                                                       const CarriedCameraMotion& motion) {
  // Both camera motions or neither: half of them would leave the other half's share of the
  // image motion unexplained.
  const bool camera_known = motion.current_from_newest && motion.newest_from_previous;
  return {camera_known ? *motion.current_from_newest : SE3(),
          camera_known ? *motion.newest_from_previous : SE3(),
          found.newest.timestamp - found.previous.timestamp};
}

Detection DetectionCarrier::carry_one(const FrameDetections& found, std::size_t i, double time,
                                      const Motions& motions, cv::Size image_size,
                                      bool with_mask) const {
  const DetectedFrame& newest = found.newest;
  const Detection& detection = newest.detections[i];
  const Detection source = with_mask ? detection : box_only(detection);
  const std::optional<float> depth = newest.object_depth_of(i);
  const cv::Matx33d by_camera = plane_homography(camera_, motions.current_from_newest, depth);
  const Detection* match = nullptr;
  cv::Matx33d camera_part = cv::Matx33d::eye();
  if (found.has_previous && motions.interval > 0.0 && moves_by_itself_(detection)) {
    camera_part = plane_homography(camera_, motions.newest_from_previous, depth);
    match = same_object(detection, found.previous.detections, camera_part, image_size);
  }
  if (match == nullptr) {
    return warp_detection(source, by_camera, image_size);
  }
  // The object's own image motion: where it is, less where the camera alone took it.
  const cv::Point2d own = centre_of(detection.box) - apply(camera_part, centre_of(match->box));
  const double scale = (time - newest.timestamp) / motions.interval;
  const cv::Matx33d shift(1, 0, scale * own.x, 0, 1, scale * own.y, 0, 0, 1);
  // Extrapolated from two noisy boxes, the own motion is a guess: the mask goes where it says,
  // the box spans both where it says and where the camera alone puts the object (only that
  // box is needed of the camera-only warp).
  const cv::Rect2f camera_box = warp_detection(box_only(detection), by_camera, image_size).box;
  return span_both(warp_detection(source, shift * by_camera, image_size), camera_box, image_size);
}

std::vector<Detection> DetectionCarrier::carry_each(const FrameDetections& found, double time,
                                                    const CarriedCameraMotion& motion,
                                                    cv::Size image_size, bool with_mask,
                                                    std::vector<std::size_t>& sources) const {
  sources.clear();
  if (expired(found.newest.timestamp, time)) {
    return {};
  }
  const Motions motions = motions_of(found, motion);
  std::vector<Detection> carried;
  carried.reserve(found.newest.detections.size());
  for (std::size_t i = 0; i < found.newest.detections.size(); ++i) {
    Detection moved = carry_one(found, i, time, motions, image_size, with_mask);
    if (!moved.box.empty()) {
      carried.push_back(std::move(moved));
      sources.push_back(i);
    }
  }
  return carried;
}

std::vector<Detection> DetectionCarrier::carry(const FrameDetections& found, double time,
                                               const CarriedCameraMotion& motion,
                                               cv::Size image_size) const {
  std::vector<std::size_t> sources;
  return carry_each(found, time, motion, image_size, true, sources);
}

std::vector<Detection> DetectionCarrier::carry_recut(const FrameDetections& found, double time,
                                                     const CarriedCameraMotion& motion,
                                                     cv::Size image_size, const cv::Mat& depth,
                                                     const InstanceMaskSettings& masks) const {
  if (!masks.depth_masks || depth.empty()) {
    return carry(found, time, motion, image_size);  // nothing re-cuts: every mask is warped
  }
  std::vector<std::size_t> sources;
  std::vector<Detection> carried = carry_each(found, time, motion, image_size, false, sources);
  recut_from_depth(carried, depth, image_size, masks);
  const Motions motions = motions_of(found, motion);
  for (std::size_t k = 0; k < carried.size(); ++k) {
    if (!carried[k].has_mask() && found.newest.detections[sources[k]].has_mask()) {
      carried[k] = carry_one(found, sources[k], time, motions, image_size, true);
    }
  }
  return carried;
}

std::vector<DetectionCarrier::Missed> DetectionCarrier::missed(
    const DetectedFrame& earlier, const std::vector<Detection>& current,
    const std::optional<SE3>& current_from_earlier, cv::Size image_size) const {
  std::vector<Missed> lost;
  for (std::size_t i = 0; i < earlier.detections.size(); ++i) {
    const Detection& detection = earlier.detections[i];
    if (!moves_by_itself_(detection)) {
      continue;
    }
    const cv::Matx33d by_camera =
        plane_homography(camera_, current_from_earlier.value_or(SE3()), earlier.object_depth_of(i));
    Detection moved = warp_detection(detection, by_camera, image_size);
    if (!moved.box.empty() &&
        same_object(moved, current, cv::Matx33d::eye(), image_size) == nullptr) {
      lost.push_back({std::move(moved), i});
    }
  }
  return lost;
}

}  // namespace stillslam
