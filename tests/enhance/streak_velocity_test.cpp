// The velocity refitted to the tiles' streaks (enhance/streak_velocity): the image motion model
// against the exact projection, the rotation recovered from streaks of either sign despite a
// wrong one, and nothing when too few streaks agree.
#include "stillslam/enhance/streak_velocity.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "enhance/test_images.hpp"
#include "stillslam/enhance/motion_blur_kernel.hpp"

namespace stillslam {
namespace {

const PinholeCamera kVgaCamera(525.0, 525.0, 319.5, 239.5, 640, 480);
constexpr double kExposure = 0.04;

// Streaks at the centres of a 4 x 3 grid of tiles, depths 1-4 m, drawn by `velocity`; every
// other one with its sign flipped (a PSF does not say which way the path ran).
std::vector<StreakObservation> grid_streaks(const Vector6d& velocity) {
  std::vector<StreakObservation> streaks;
  for (int ty = 0; ty < 3; ++ty) {
    for (int tx = 0; tx < 4; ++tx) {
      const Eigen::Vector2d pixel(80.0 + 160.0 * tx, 80.0 + 160.0 * ty);
      const double depth = 1.0 + tx + 0.5 * ty;
      const Eigen::Vector2d extent = kernel_extent(
          motion_blur_kernel(kVgaCamera, pixel, depth, velocity, kExposure, 64, 100.0));
      const double sign = (tx + ty) % 2 == 0 ? 1.0 : -1.0;
      streaks.push_back({pixel, depth, sign * extent});
    }
  }
  return streaks;
}

TEST(ImageMotion, IsTheDerivativeOfTheProjectionAlongTheTwist) {
  const Vector6d velocity = test::twist({0.3, -0.1, 0.2}, {0.4, -0.7, 0.2});
  for (const Eigen::Vector2d& pixel :
       {Eigen::Vector2d(100.0, 400.0), Eigen::Vector2d(600.0, 50.0)}) {
    const Eigen::Vector3d point = kVgaCamera.unproject(pixel, 2.5);
    constexpr double kStep = 1e-6;
    const Eigen::Vector2d numeric = (kVgaCamera.project(SE3::exp(kStep * velocity) * point) -
                                     kVgaCamera.project(SE3::exp(-kStep * velocity) * point)) /
                                    (2.0 * kStep);
    const ImageMotion motion = image_motion(kVgaCamera, pixel, 2.5, velocity);
    EXPECT_NEAR((motion.rate - numeric).norm(), 0.0, 1e-4 * numeric.norm());
    // Linear in the rotation: the derivative predicts a change of the rotation exactly.
    const Eigen::Vector3d turn(0.05, 0.02, -0.03);
    const Vector6d turned = test::twist(velocity.head<3>(), velocity.tail<3>() + turn);
    EXPECT_NEAR((image_motion(kVgaCamera, pixel, 2.5, turned).rate -
                 (motion.rate + motion.by_rotation * turn))
                    .norm(),
                0.0, 1e-9);
  }
}

TEST(StreakVelocity, RecoversTheRotationFromStreaksOfEitherSignDespiteAWrongOne) {
  // A hand-held turn of about 1 rad/s, predicted 0.5 rad/s off on every axis.
  const Vector6d truth = test::twist({0.1, 0.0, 0.05}, {0.3, -0.9, 0.15});
  const Vector6d predicted = test::twist({0.1, 0.0, 0.05}, {-0.2, -0.4, 0.65});
  std::vector<StreakObservation> streaks = grid_streaks(truth);
  streaks[5].extent = {-4.0, 9.0};  // a tile whose dip was the scene's, not the blur's
  const auto refined = refine_velocity_from_streaks(kVgaCamera, streaks, predicted, kExposure, {});
  ASSERT_TRUE(refined.has_value());
  EXPECT_EQ(refined->head<3>(), predicted.head<3>());  // the translation is the prediction's
  // The kernels' extents are of the curved exact path, the model is the linear one: 1 %.
  EXPECT_LT((refined->tail<3>() - truth.tail<3>()).norm(), 0.01 * truth.tail<3>().norm());
}

TEST(StreakVelocity, TooFewAgreeingStreaksGiveNothing) {
  const Vector6d truth = test::twist({0.1, 0.0, 0.05}, {0.3, -0.9, 0.15});
  const Vector6d predicted = test::twist({0.1, 0.0, 0.05}, {-0.2, -0.4, 0.65});
  std::vector<StreakObservation> streaks = grid_streaks(truth);
  streaks.resize(2);
  EXPECT_FALSE(refine_velocity_from_streaks(kVgaCamera, streaks, predicted, kExposure, {}));
  // Three streaks that no one rotation draws.
  streaks = grid_streaks(truth);
  streaks.resize(3);
  streaks[0].extent = {0.0, 12.0};
  streaks[1].extent = {12.0, 0.0};
  streaks[2].extent = {8.0, 8.0};
  EXPECT_FALSE(refine_velocity_from_streaks(kVgaCamera, streaks, predicted, kExposure, {}));
}

}  // namespace
}  // namespace stillslam
