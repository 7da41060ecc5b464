#include "stillslam/eval/ate.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

// A helix sampled at 30 Hz, so positions are spread in all three axes.
Trajectory helix(int count, double first_stamp = 100.0) {
  Trajectory trajectory;
  for (int i = 0; i < count; ++i) {
    const double t = i / 30.0;
    const Eigen::Vector3d position(std::cos(t), std::sin(t), 0.3 * t);
    trajectory.push_back(
        {first_stamp + t, SE3(so3_exp(Eigen::Vector3d(0.1 * t, 0.2, -0.05 * t)), position)});
  }
  return trajectory;
}

Trajectory moved(const Trajectory& trajectory, const Sim3& world_change, double stamp_shift = 0.0) {
  Trajectory result;
  for (const auto& [stamp, pose] : trajectory) {
    result.push_back({stamp + stamp_shift, SE3(world_change.rotation() * pose.rotation(),
                                               world_change * pose.translation())});
  }
  return result;
}

const Sim3 kWorldChange(1.0, SE3(so3_exp(Eigen::Vector3d(0.3, 0.2, -1.0)),
                                 Eigen::Vector3d(2.0, -1.0, 0.5)));

TEST(ComputeAte, RigidlyMovedCopyHasZeroErrorAfterSe3Alignment) {
  const Trajectory gt = helix(90);
  const AteResult result = compute_ate(gt, moved(gt, kWorldChange));
  EXPECT_EQ(result.statistics.pairs, 90U);
  EXPECT_LT(result.statistics.max, 1e-9);
  // The alignment maps the estimate back into the ground-truth frame.
  EXPECT_LT((result.alignment.matrix() - kWorldChange.inverse().matrix()).cwiseAbs().maxCoeff(),
            1e-9);
}

TEST(ComputeAte, NoAlignmentMeasuresTheRawDifference) {
  const Trajectory gt = helix(40);
  const Sim3 shift(1.0, SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.0, 0.25, 0.0)));
  AteOptions options;
  options.alignment = Alignment::none;
  const AteResult result = compute_ate(gt, moved(gt, shift), options);
  EXPECT_NEAR(result.statistics.rmse, 0.25, 1e-12);
  EXPECT_NEAR(result.statistics.min, 0.25, 1e-12);
  EXPECT_NEAR(result.statistics.std, 0.0, 1e-12);
}

// A second session continued in the first one's frame is scored with the first one's alignment,
// not re-fitted: here the second half of a trajectory that drifted by 0.1 m is scored with the
// alignment of its first half, so the drift shows instead of being aligned away.
TEST(ComputeAte, GivenAlignmentIsAppliedAsIs) {
  const Trajectory gt = helix(80);
  const Trajectory first_half(gt.begin(), gt.begin() + 40);
  const Trajectory second_half(gt.begin() + 40, gt.end());
  const AteResult first = compute_ate(gt, moved(first_half, kWorldChange));
  const Sim3 drift(1.0, SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.1, 0.0, 0.0)));
  const Trajectory drifted = moved(moved(second_half, kWorldChange), drift);
  AteOptions given;
  given.given_alignment = first.alignment;
  const AteResult scored = compute_ate(gt, drifted, given);
  // kWorldChange's scale is 1, so the drift stays 0.1 m in the ground truth's frame.
  EXPECT_NEAR(scored.statistics.rmse, 0.1, 1e-9);
  EXPECT_NEAR(scored.statistics.std, 0.0, 1e-9);
  EXPECT_LT(compute_ate(gt, drifted).statistics.rmse, 1e-9);  // re-fitting hides the drift
}

TEST(ComputeAte, Sim3AlignmentRemovesAnUnknownScale) {
  const Trajectory gt = helix(60);
  const Sim3 monocular(0.2, kWorldChange.rigid());
  AteOptions options;
  options.alignment = Alignment::sim3;
  const AteResult sim3 = compute_ate(gt, moved(gt, monocular), options);
  EXPECT_LT(sim3.statistics.max, 1e-9);
  EXPECT_NEAR(sim3.alignment.scale(), 5.0, 1e-9);
  options.alignment = Alignment::se3;
  EXPECT_GT(compute_ate(gt, moved(gt, monocular), options).statistics.rmse, 0.1);
}

TEST(ComputeAte, PerFrameErrorsFollowTheAssociation) {
  const Trajectory gt = helix(30);
  Trajectory estimate = moved(gt, Sim3(), 0.004);  // 4 ms late, well inside 20 ms
  estimate.erase(estimate.begin() + 10);           // one dropped pose
  AteOptions options;
  options.alignment = Alignment::none;
  const AteResult result = compute_ate(gt, estimate, options);
  ASSERT_EQ(result.errors.size(), 29U);
  EXPECT_EQ(result.statistics.pairs, 29U);
  EXPECT_DOUBLE_EQ(result.errors[10].timestamp, gt[11].timestamp + 0.004);
  EXPECT_DOUBLE_EQ(result.errors[10].gt_timestamp, gt[11].timestamp);
  EXPECT_LT(result.statistics.max, 1e-12);
}

TEST(ComputeAte, TooFewAssociationsIsAnError) {
  const Trajectory gt = helix(30);
  EXPECT_THROW(compute_ate(gt, moved(gt, Sim3(), 10.0)), Error);
}

}  // namespace
}  // namespace stillslam
