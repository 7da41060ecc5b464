// Object proposals from depth alone, on a ray-cast room: a camera 1.2 m above the floor looking
// at a wall 4 m away, with a box standing on the floor 2 m in front of it (its front face meets
// the floor with no depth step: only the crease separates them).
#include "stillslam/semantics/depth_segments.hpp"

#include <algorithm>
#include <optional>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace stillslam {
namespace {

constexpr double kFocal = 525.0;
constexpr double kCameraHeight = 1.2;
constexpr double kWall = 4.0;

struct Room {
  cv::Mat depth;     // CV_32F metres
  cv::Mat box_face;  // CV_8U, 255 where the box's front face is seen
};

// Box front face at z = box_z, x in [-0.3, 0.3], standing on the floor up to `box_height`.
Room ray_cast_room(std::optional<double> box_z, double box_height = 0.8) {
  Room room{cv::Mat(480, 640, CV_32F), cv::Mat(480, 640, CV_8U, cv::Scalar(0))};
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const double x = (u - 319.5) / kFocal;
      const double y = (v - 239.5) / kFocal;  // down
      double z = kWall;
      if (y > 0.0) {
        z = std::min(z, kCameraHeight / y);  // the floor
      }
      if (box_z) {
        const double bx = x * *box_z;
        const double by = y * *box_z;
        if (std::abs(bx) <= 0.3 && by >= kCameraHeight - box_height && by <= kCameraHeight &&
            *box_z < z) {
          z = *box_z;
          room.box_face.at<std::uint8_t>(v, u) = 255;
        }
      }
      room.depth.at<float>(v, u) = static_cast<float>(z);
    }
  }
  return room;
}

cv::Mat full_mask(const Detection& detection, cv::Size size) {
  cv::Mat mask(size, CV_8U, cv::Scalar(0));
  detection.mask.copyTo(mask(detection.mask_roi));
  return mask;
}

TEST(DepthSegments, ProposeTheBoxStandingOnTheFloorAndNotTheWall) {
  const Room room = ray_cast_room(2.0);
  const auto proposals = propose_depth_segments(room.depth, {});
  // The box, and the pieces of floor it cuts off the floor's far side (the region-state test
  // keeps what does not move; the floor seen across the whole view is never proposed).
  ASSERT_FALSE(proposals.empty());
  const auto overlap = [&](const Detection& detection) {
    return cv::countNonZero(full_mask(detection, room.depth.size()) & room.box_face);
  };
  const auto box = std::max_element(
      proposals.begin(), proposals.end(),
      [&](const Detection& a, const Detection& b) { return overlap(a) < overlap(b); });
  EXPECT_EQ(box->class_name, kDepthSegmentClass);
  const cv::Mat mask = full_mask(*box, room.depth.size());
  const double face = cv::countNonZero(room.box_face);
  EXPECT_GT(overlap(*box) / face, 0.95);
  EXPECT_LT(cv::countNonZero(mask & ~room.box_face) / face, 0.05);
  // Nothing proposed reaches up into the wall (above the box's top edge, rows < 346).
  cv::Mat proposed(room.depth.size(), CV_8U, cv::Scalar(0));
  for (const Detection& detection : proposals) {
    proposed |= full_mask(detection, room.depth.size());
  }
  EXPECT_EQ(cv::countNonZero(proposed.rowRange(0, 340)), 0);
}

TEST(DepthSegments, ProposeNothingInAnEmptyRoom) {
  EXPECT_TRUE(propose_depth_segments(ray_cast_room(std::nullopt).depth, {}).empty());
}

TEST(DepthSegments, ProposeNothingWithoutDepth) {
  EXPECT_TRUE(propose_depth_segments(cv::Mat(), {}).empty());
  EXPECT_TRUE(propose_depth_segments(cv::Mat(480, 640, CV_32F, cv::Scalar(0)), {}).empty());
}

TEST(DepthSegments, LeaveSurfacesLargerThanTheMaximumToTheBackground) {
  // A box 1.6 m high 1 m away fills more than a quarter of the view: a wall to the proposals.
  const Room near = ray_cast_room(1.0, 1.6);
  const double face = cv::countNonZero(near.box_face);
  ASSERT_GT(face, 0.25 * static_cast<double>(near.box_face.total()));
  const auto largest_overlap = [&](const DepthSegmentSettings& settings) {
    double largest = 0.0;
    for (const Detection& detection : propose_depth_segments(near.depth, settings)) {
      largest = std::max<double>(
          largest, cv::countNonZero(full_mask(detection, near.depth.size()) & near.box_face));
    }
    return largest / face;
  };
  EXPECT_EQ(largest_overlap({}), 0.0);
  DepthSegmentSettings larger;
  larger.max_area_share = 0.6;
  EXPECT_GT(largest_overlap(larger), 0.95);
}

}  // namespace
}  // namespace stillslam
