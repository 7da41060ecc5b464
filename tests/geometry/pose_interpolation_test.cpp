// A trajectory's pose between two of its poses: translation on the segment, rotation on the arc.
#include "stillslam/geometry/pose_interpolation.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace stillslam {
namespace {

Trajectory two_poses() {
  const Eigen::Quaterniond turned(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  return {{1.0, SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 0))},
          {2.0, SE3(turned, Eigen::Vector3d(2, 4, 0))}};
}

TEST(PoseInterpolation, GoesAlongTheSegmentAndTheArc) {
  const auto quarter = pose_at(two_poses(), 1.25);
  ASSERT_TRUE(quarter);
  EXPECT_TRUE(quarter->translation().isApprox(Eigen::Vector3d(0.5, 1.0, 0.0)));
  const Eigen::AngleAxisd angle(quarter->rotation());
  EXPECT_NEAR(angle.angle(), M_PI / 8, 1e-12);
  EXPECT_TRUE(angle.axis().isApprox(Eigen::Vector3d::UnitZ()));
}

TEST(PoseInterpolation, GivesTheListedPosesAndNothingOutside) {
  const auto trajectory = two_poses();
  EXPECT_TRUE(pose_at(trajectory, 1.0)->translation().isZero());
  EXPECT_TRUE(pose_at(trajectory, 2.0)->translation().isApprox(Eigen::Vector3d(2, 4, 0)));
  EXPECT_FALSE(pose_at(trajectory, 0.999));
  EXPECT_FALSE(pose_at(trajectory, 2.001));
  EXPECT_FALSE(pose_at(Trajectory{}, 1.0));
}

}  // namespace
}  // namespace stillslam
