// Carrying an earlier frame's detections to the current frame: a known camera motion and the
// object's depth move a synthetic mask to where the object is seen now (checked against the
// object rendered independently, by casting the new camera's rays onto it); a person goes on
// moving as between its last two detections; the carried box takes its mask from the current
// depth; and a detection past the expiry age is dropped.
#include "stillslam/dynamics/carried_detections.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "stillslam/geometry/so3.hpp"

namespace stillslam {
namespace {

const cv::Size kImage(640, 480);
const PinholeCamera kCamera(525, 525, 319.5, 239.5, 640, 480);

// A flat elliptical object (a person's silhouette, 0.5 m by 1.4 m) facing the first camera at
// 2 m, its centre on the optical axis offset by `centre` (metres, first camera's frame).
struct FlatObject {
  Eigen::Vector3d centre{0.1, 0.0, 2.0};
  double half_width = 0.25;
  double half_height = 0.7;

  [[nodiscard]] bool contains(const Eigen::Vector3d& point) const {
    const double x = (point.x() - centre.x()) / half_width;
    const double y = (point.y() - centre.y()) / half_height;
    return x * x + y * y <= 1.0;
  }
};

// The object's image in a camera at camera_from_first: each pixel's ray meets the object's
// plane z = centre.z of the first camera, or misses the object.
cv::Mat render(const FlatObject& object, const SE3& camera_from_first) {
  const SE3 first_from_camera = camera_from_first.inverse();
  cv::Mat image(kImage, CV_8U, cv::Scalar(0));
  for (int v = 0; v < kImage.height; ++v) {
    for (int u = 0; u < kImage.width; ++u) {
      const Eigen::Vector3d ray =
          first_from_camera.rotation_matrix() *
          kCamera.unproject({static_cast<double>(u), static_cast<double>(v)}, 1.0);
      const Eigen::Vector3d origin = first_from_camera.translation();
      const double along = (object.centre.z() - origin.z()) / ray.z();
      if (along > 0.0 && object.contains(origin + along * ray)) {
        image.at<unsigned char>(v, u) = 255;
      }
    }
  }
  return image;
}

// A detection of the rendered object: its bounding box and box-local mask.
Detection detection_of(const cv::Mat& rendered) {
  Detection detection;
  detection.class_id = 0;
  detection.class_name = "person";
  const cv::Rect box = cv::boundingRect(rendered);
  detection.box = cv::Rect2f(box);
  detection.mask_roi = pixel_rect(detection.box, kImage);
  detection.mask = rendered(detection.mask_roi).clone();
  return detection;
}

cv::Mat full_image_mask(const Detection& detection) {
  cv::Mat image(kImage, CV_8U, cv::Scalar(0));
  if (detection.has_mask()) {
    detection.mask.copyTo(image(detection.mask_roi));
  }
  return image;
}

double pixel_iou(const cv::Mat& a, const cv::Mat& b) {
  const int both = cv::countNonZero(a & b);
  const int either = cv::countNonZero(a | b);
  return either > 0 ? static_cast<double>(both) / either : 0.0;
}

// Depth of the scene: the object at its plane, a wall 4 m away behind it.
cv::Mat depth_of(const cv::Mat& rendered, double object_depth) {
  cv::Mat depth(kImage, CV_32F, cv::Scalar(4.0F));
  depth.setTo(static_cast<float>(object_depth), rendered);
  return depth;
}

FrameDetections carried_from(const Detection& detection, const cv::Mat& depth, double time) {
  FrameDetections found;
  found.own_frame = false;
  found.newest.detections = {detection};
  found.newest.timestamp = time;
  found.newest.depth = depth;
  return found;
}

float before_box_x(const cv::Mat& rendered) {
  return static_cast<float>(cv::boundingRect(rendered).x);
}

DetectionCarrier carrier(double max_age_ms = 1000.0) {
  return DetectionCarrier(kCamera, max_age_ms,
                          [](const Detection& d) { return d.class_name == "person"; });
}

TEST(CarriedDetections, CameraMotionAndObjectDepthWarpTheMaskToWhereTheObjectIsSeen) {
  const FlatObject object;
  const cv::Mat before = render(object, SE3());
  // The camera pans 3 degrees left and moves 8 cm right and 5 cm forward: the object moves
  // ~25 px in the image.
  const SE3 current_from_first(so3_exp(Eigen::Vector3d(0.0, -0.05, 0.01)),
                               Eigen::Vector3d(-0.08, 0.01, -0.05));
  const cv::Mat after = render(object, current_from_first);
  const Detection detection = detection_of(before);

  CarriedCameraMotion motion;
  motion.current_from_newest = current_from_first;
  motion.newest_from_previous = SE3();
  const std::vector<Detection> carried =
      carrier().carry(carried_from(detection, depth_of(before, 2.0), 1.0), 1.1, motion, kImage);
  ASSERT_EQ(carried.size(), 1U);
  const double warped_iou = pixel_iou(full_image_mask(carried[0]), after);
  const double unwarped_iou = pixel_iou(before, after);
  EXPECT_GT(warped_iou, 0.95);
  EXPECT_LT(unwarped_iou, 0.6);  // the test is not passed by leaving the mask where it was
  const cv::Rect truth_box = cv::boundingRect(after);
  // The box is the warped box's bounding box: around the object's, a little wider where the
  // pan turns the rectangle into a trapezoid.
  EXPECT_NEAR(carried[0].box.x, truth_box.x, 2.0);
  EXPECT_GE(carried[0].box.width, truth_box.width - 1.0);
  EXPECT_LE(carried[0].box.width, 1.05 * truth_box.width);
}

TEST(CarriedDetections, TheObjectsDepthDecidesHowFarATranslationMovesIt) {
  const SE3 sideways(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.1, 0.0, 0.0));
  for (const double z : {1.0, 3.0}) {
    FlatObject object;
    object.centre = {0.0, 0.0, z};
    const cv::Mat before = render(object, SE3());
    const cv::Mat after = render(object, sideways);
    CarriedCameraMotion motion{sideways, SE3()};
    const auto carried = carrier().carry(
        carried_from(detection_of(before), depth_of(before, z), 1.0), 1.1, motion, kImage);
    ASSERT_EQ(carried.size(), 1U);
    EXPECT_GT(pixel_iou(full_image_mask(carried[0]), after), 0.95) << z << " m";
  }
}

TEST(CarriedDetections, APersonGoesOnMovingAsBetweenItsLastTwoDetections) {
  // The camera stands still; the person moved 12 px right in 0.1 s.
  Detection previous;
  previous.class_id = 0;
  previous.class_name = "person";
  previous.box = cv::Rect2f(200, 100, 60, 200);
  previous.mask_roi = pixel_rect(previous.box, kImage);
  previous.mask = cv::Mat(previous.mask_roi.size(), CV_8U, cv::Scalar(255));
  Detection newest = previous;
  newest.box.x += 12.0F;
  newest.mask_roi = pixel_rect(newest.box, kImage);

  FrameDetections found = carried_from(newest, cv::Mat(kImage, CV_32F, cv::Scalar(2.0F)), 1.1);
  found.previous.detections = {previous};
  found.previous.timestamp = 1.0;
  found.has_previous = true;
  const CarriedCameraMotion still{SE3(), SE3()};
  const auto carried = carrier().carry(found, 1.15, still, kImage);
  ASSERT_EQ(carried.size(), 1U);
  // +6 px in the next 0.05 s: the mask moved there; the box also keeps where the camera alone
  // would have left the person (the extrapolation is a guess).
  ASSERT_TRUE(carried[0].has_mask());
  cv::Mat columns;
  cv::reduce(carried[0].mask, columns, 0, cv::REDUCE_MAX);
  cv::Point first_column;
  cv::minMaxLoc(columns, nullptr, nullptr, nullptr, &first_column);
  EXPECT_EQ(carried[0].mask_roi.x + first_column.x, 218);
  EXPECT_NEAR(carried[0].box.x, 212.0F, 0.5F);
  EXPECT_NEAR(carried[0].box.x + carried[0].box.width, 218.0F + 60.0F, 0.5F);

  // A chair (not a class that moves by itself) stays where the camera puts it.
  found.newest.detections[0].class_name = "chair";
  found.previous.detections[0].class_name = "chair";
  const auto chair = carrier().carry(found, 1.15, still, kImage);
  ASSERT_EQ(chair.size(), 1U);
  EXPECT_NEAR(chair[0].box.x, 212.0F, 0.5F);
}

TEST(CarriedDetections, UseTheDepthsTheDetectionThreadTook) {
  const FlatObject object;
  const cv::Mat before = render(object, SE3());
  const SE3 current_from_first(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.1, 0.0, 0.0));
  CarriedCameraMotion motion;
  motion.current_from_newest = current_from_first;
  motion.newest_from_previous = SE3();
  const FrameDetections bare = carried_from(detection_of(before), depth_of(before, 2.0), 1.0);
  FrameDetections published = bare;
  fill_object_depths(published.newest);
  const std::vector<Detection> computed = carrier().carry(bare, 1.1, motion, kImage);
  const std::vector<Detection> taken = carrier().carry(published, 1.1, motion, kImage);
  ASSERT_EQ(computed.size(), 1U);
  ASSERT_EQ(taken.size(), 1U);
  EXPECT_EQ(taken[0].box, computed[0].box);
  EXPECT_EQ(cv::countNonZero(full_image_mask(taken[0]) != full_image_mask(computed[0])), 0);

  // They are what it warps by: a depth of 1 m instead of the object's 2 m moves it twice as far.
  published.newest.object_depths = {1.0F};
  const std::vector<Detection> nearer = carrier().carry(published, 1.1, motion, kImage);
  ASSERT_EQ(nearer.size(), 1U);
  const double shift_at_2m = computed[0].box.x - before_box_x(before);
  EXPECT_NEAR(nearer[0].box.x - before_box_x(before), 2.0 * shift_at_2m, 1.5);
}

TEST(CarriedDetections, AnExpiredDetectionIsNotCarried) {
  const cv::Mat before = render(FlatObject{}, SE3());
  const FrameDetections found = carried_from(detection_of(before), depth_of(before, 2.0), 1.0);
  const CarriedCameraMotion still{SE3(), SE3()};
  const DetectionCarrier young_enough = carrier(150.0);
  EXPECT_EQ(young_enough.carry(found, 1.1, still, kImage).size(), 1U);
  EXPECT_TRUE(young_enough.carry(found, 1.2, still, kImage).empty());
  EXPECT_TRUE(young_enough.expired(1.0, 1.2));
  EXPECT_FALSE(young_enough.expired(1.0, 1.1));
}

TEST(CarriedDetections, TheCarriedBoxGetsItsMaskFromTheCurrentDepth) {
  // The person raised an arm since the detection, inside the carried box: the carried mask
  // lacks it, the current depth has it.
  const cv::Mat before = render(FlatObject{}, SE3());
  Detection carried = detection_of(before);
  const cv::Rect box = carried.mask_roi;
  const cv::Rect arm(box.x + box.width / 2, box.y + 40, box.width / 2 - 1, 12);
  cv::Mat now = before.clone();
  now(arm).setTo(255);
  const cv::Mat new_pixels = now & ~before;
  ASSERT_GT(cv::countNonZero(new_pixels), 100);
  std::vector<Detection> detections = {carried};
  recut_from_depth(detections, depth_of(now, 2.0), kImage, InstanceMaskSettings{});
  ASSERT_EQ(detections.size(), 1U);
  const cv::Mat recut = full_image_mask(detections[0]);
  EXPECT_GT(pixel_iou(recut, now), 0.9);
  EXPECT_GT(cv::countNonZero(recut & new_pixels), cv::countNonZero(new_pixels) * 9 / 10);

  // Without depth the warped mask stays.
  std::vector<Detection> without_depth = {carried};
  recut_from_depth(without_depth, {}, kImage, InstanceMaskSettings{});
  EXPECT_EQ(pixel_iou(full_image_mask(without_depth[0]), before), 1.0);
}

TEST(CarriedDetections, CarryRecutGivesWhatCarryThenRecutGive) {
  // Two people: one walking (own motion spanned) whose current depth gives its mask again, and
  // one whose box has no depth now (the warped mask must stay); and a chair.
  const FlatObject walker;
  FlatObject out_of_range;
  out_of_range.centre = {-0.6, 0.1, 2.5};
  const SE3 current_from_newest(so3_exp(Eigen::Vector3d(0.0, -0.03, 0.0)),
                                Eigen::Vector3d(-0.05, 0.0, 0.0));
  const cv::Mat walker_before = render(walker, SE3());
  const cv::Mat other_before = render(out_of_range, SE3());
  Detection walking = detection_of(walker_before);
  Detection previous_walking = walking;
  previous_walking.box.x -= 10.0F;
  previous_walking.mask_roi = pixel_rect(previous_walking.box, kImage);
  Detection other = detection_of(other_before);
  Detection chair = other;
  chair.class_id = 56;
  chair.class_name = "chair";

  FrameDetections found = carried_from(walking, depth_of(walker_before, 2.0), 1.0);
  found.newest.detections.push_back(other);
  found.newest.detections.push_back(chair);
  found.previous.detections = {previous_walking};
  found.previous.timestamp = 0.9;
  found.has_previous = true;
  fill_object_depths(found.newest);
  const CarriedCameraMotion motion{current_from_newest, SE3()};

  cv::Mat now = depth_of(render(walker, current_from_newest), 2.0);
  const cv::Mat other_now = render(out_of_range, current_from_newest);
  cv::Rect hole = cv::boundingRect(other_now);
  hole = cv::Rect(hole.x - 40, hole.y - 40, hole.width + 80, hole.height + 80) &
         cv::Rect(cv::Point(), kImage);
  now(hole).setTo(0.0F);

  std::vector<Detection> expected = carrier().carry(found, 1.1, motion, kImage);
  recut_from_depth(expected, now, kImage, InstanceMaskSettings{});
  const std::vector<Detection> carried =
      carrier().carry_recut(found, 1.1, motion, kImage, now, InstanceMaskSettings{});
  ASSERT_EQ(carried.size(), 3U);
  ASSERT_EQ(expected.size(), carried.size());
  for (std::size_t i = 0; i < carried.size(); ++i) {
    EXPECT_EQ(carried[i].box, expected[i].box) << i;
    EXPECT_EQ(carried[i].mask_roi, expected[i].mask_roi) << i;
    ASSERT_TRUE(carried[i].has_mask()) << i;
    EXPECT_EQ(cv::countNonZero(full_image_mask(carried[i]) != full_image_mask(expected[i])), 0)
        << i;
  }
  // The test takes both ways: one mask re-cut from the depth, the others warped.
  EXPECT_GT(pixel_iou(full_image_mask(carried[0]), render(walker, current_from_newest)), 0.8);
  EXPECT_GT(pixel_iou(full_image_mask(carried[1]), other_now), 0.8);
}

TEST(CarriedDetections, APersonTheDetectorLostIsMissedAndOneItFoundIsNot) {
  const cv::Mat before = render(FlatObject{}, SE3());
  DetectedFrame earlier;
  earlier.detections = {detection_of(before)};
  earlier.timestamp = 1.0;
  earlier.depth = depth_of(before, 2.0);
  // A chair beside him moves with the camera only: never held.
  Detection chair = detection_of(render(FlatObject{{-0.6, 0.2, 2.5}, 0.2, 0.3}, SE3()));
  chair.class_name = "chair";
  earlier.detections.push_back(chair);
  const SE3 current_from_earlier(so3_exp(Eigen::Vector3d(0.0, -0.03, 0.0)),
                                 Eigen::Vector3d(-0.05, 0.0, 0.0));
  const cv::Mat after = render(FlatObject{}, current_from_earlier);

  // This frame's detector found nobody: the person is missed, carried to where he is now.
  const auto lost = carrier().missed(earlier, {}, current_from_earlier, kImage);
  ASSERT_EQ(lost.size(), 1U);
  EXPECT_EQ(lost[0].source, 0U);
  EXPECT_GT(pixel_iou(full_image_mask(lost[0].detection), after), 0.85);

  // It found him: nothing is missed.
  EXPECT_TRUE(
      carrier().missed(earlier, {detection_of(after)}, current_from_earlier, kImage).empty());
}

TEST(PlaneHomography, IsTheIdentityWithoutMotionAndKRKInverseAtInfinity) {
  const cv::Matx33d still = plane_homography(kCamera, SE3(), 2.0F);
  EXPECT_LT(cv::norm(still - cv::Matx33d::eye()), 1e-9);
  const SE3 moved(so3_exp(Eigen::Vector3d(0.0, 0.02, 0.0)), Eigen::Vector3d(0.5, 0.0, 0.0));
  const cv::Matx33d far = plane_homography(kCamera, moved, std::nullopt);
  const cv::Matx33d rotation_only =
      plane_homography(kCamera, SE3(moved.rotation(), Eigen::Vector3d::Zero()), 2.0F);
  EXPECT_LT(cv::norm(far - rotation_only), 1e-9);
}

}  // namespace
}  // namespace stillslam
