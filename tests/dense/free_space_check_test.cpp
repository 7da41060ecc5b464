// The free-space check on hand-made depth images: cameras side by side looking at a wall 3 m
// away. A box that stands in front of the wall in some views and not in others is transient
// where the others see the wall through it; a box present in every view, with its occlusion
// edges, noisy depth and centimetre pose errors, is not.
#include <gtest/gtest.h>

#include <random>

#include "stillslam/camera/depth_noise.hpp"
#include "stillslam/dense/free_space_check.hpp"

namespace stillslam {
namespace {

constexpr int kCheckWidth = 160;
constexpr int kCheckHeight = 120;
constexpr double kWallDepth = 3.0;  // m, the plane z = 3 in the world
constexpr double kBoxDepth = 1.5;
constexpr double kBoxHalf = 0.25;  // the box's front face: |x|, |y| <= 0.25 m at z = 1.5

PinholeCamera camera() {
  return PinholeCamera(150.0, 150.0, 80.0, 60.0, kCheckWidth, kCheckHeight);
}

SE3 camera_at(double x) {
  return SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0.0, 0.0));
}

// Depth of the wall, and of the box's front face where it is in the way, seen from camera_at(x);
// with `noise`, Kinect-like axial noise (camera/depth_noise.hpp).
cv::Mat render(double x, bool with_box, std::mt19937* noise = nullptr) {
  const PinholeCamera cam = camera();
  cv::Mat depth(kCheckHeight, kCheckWidth, CV_32FC1);
  std::normal_distribution<double> normal;
  for (int v = 0; v < kCheckHeight; ++v) {
    for (int u = 0; u < kCheckWidth; ++u) {
      const Eigen::Vector3d ray = cam.unproject({u, v}, 1.0);
      const double box_x = x + kBoxDepth * ray.x();
      const double box_y = kBoxDepth * ray.y();
      const bool on_box = with_box && std::abs(box_x) <= kBoxHalf && std::abs(box_y) <= kBoxHalf;
      double z = on_box ? kBoxDepth : kWallDepth;
      if (noise != nullptr) {
        z += axial_depth_sigma(z) * normal(*noise);
      }
      depth.at<float>(v, u) = static_cast<float>(z);
    }
  }
  return depth;
}

cv::Mat box_pixels(const cv::Mat& with_box) {
  return with_box < static_cast<float>(0.5 * (kBoxDepth + kWallDepth));
}

TEST(FreeSpaceCheck, ABoxOthersSeeThroughIsTransientAndTheWallIsNot) {
  FreeSpaceCheck check(FreeSpaceSettings{}, camera());
  const std::vector<double> positions{0.0, 0.1, -0.3, 0.3, -0.45};
  for (std::size_t i = 0; i < positions.size(); ++i) {
    check.add_view(render(positions[i], i < 2), camera_at(positions[i]));  // box in 0 and 1
  }
  const cv::Mat depth = render(0.0, true);
  const cv::Mat box = box_pixels(depth);
  ASSERT_GT(cv::countNonZero(box), 1000);
  const cv::Mat transient = check.transient_mask(0, depth);
  ASSERT_EQ(transient.size(), depth.size());

  const int box_flagged = cv::countNonZero(transient & box);
  const int wall_flagged = cv::countNonZero(transient & ~box);
  // Views 2-4 see the wall through all of the box: every box pixel is flagged but those of the
  // grid blocks the 3 x 3 opening trims at its outline.
  EXPECT_GE(box_flagged, 0.9 * cv::countNonZero(box));
  // At most a block's width around the box.
  EXPECT_LE(wall_flagged, 2 * (kCheckWidth + kCheckHeight));
  EXPECT_EQ(cv::countNonZero(transient(cv::Rect(0, 0, 20, kCheckHeight))), 0);
}

TEST(FreeSpaceCheck, ViewsThatAlsoSeeTheBoxAreNoWitnessesAgainstIt) {
  FreeSpaceSettings settings;
  settings.min_views = 2;
  FreeSpaceCheck check(settings, camera());
  // The box is in view 0 and in all but one other view: one view seeing through is not enough.
  const std::vector<double> positions{0.0, 0.1, -0.3, 0.3};
  for (std::size_t i = 0; i < positions.size(); ++i) {
    check.add_view(render(positions[i], i != 3), camera_at(positions[i]));
  }
  EXPECT_EQ(cv::countNonZero(check.transient_mask(0, render(0.0, true))), 0);
}

TEST(FreeSpaceCheck, AStillSceneWithNoisyDepthAndPoseErrorsLosesAlmostNothing) {
  std::mt19937 noise(7);
  std::normal_distribution<double> pose_error(0.0, 0.01);  // 1 cm, about the keyframes' ATE
  FreeSpaceCheck check(FreeSpaceSettings{}, camera());
  const std::vector<double> positions{0.0, 0.15, -0.15, 0.3, -0.3, 0.45, -0.45};
  std::vector<cv::Mat> depths;
  for (const double x : positions) {
    depths.push_back(render(x, true, &noise));
    // The pose the depth is placed with is off by ~1 cm, as an estimated pose is.
    check.add_view(depths.back(), camera_at(x + pose_error(noise)));
  }
  std::size_t flagged = 0;
  std::size_t readings = 0;
  for (std::size_t i = 0; i < depths.size(); ++i) {
    flagged += static_cast<std::size_t>(cv::countNonZero(check.transient_mask(i, depths[i])));
    readings += depths[i].total();
  }
  // The box's occlusion edges are in every view; what is flagged must stay well under 1 %.
  EXPECT_LT(static_cast<double>(flagged), 0.002 * static_cast<double>(readings));
}

TEST(FreeSpaceCheck, WitnessesAreTheViewsThatSeeMostOfTheKeyframe) {
  FreeSpaceSettings settings;
  settings.max_witnesses = 2;
  FreeSpaceCheck check(settings, camera());
  const std::vector<double> positions{0.0, 0.2, 2.5, -0.1, 40.0};
  for (const double x : positions) {
    check.add_view(render(x, false), camera_at(x));
  }
  // View 4 sees none of view 0's wall; views 3 and 1 see the most of it (the nearest), view 2
  // part of it.
  EXPECT_EQ(check.witnesses(0, render(0.0, false)), (std::vector<std::size_t>{3, 1}));
}

}  // namespace
}  // namespace stillslam
