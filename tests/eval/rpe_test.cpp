#include "stillslam/eval/rpe.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// Moves `step` metres along the camera's x axis and turns `turn` radians about its z axis per
// frame, at 10 Hz starting at 50 s.
Trajectory straight_line(int count, double step, double turn = 0.0) {
  Trajectory trajectory;
  SE3 pose;
  const SE3 motion(so3_exp(Eigen::Vector3d(0.0, 0.0, turn)), Eigen::Vector3d(step, 0.0, 0.0));
  for (int i = 0; i < count; ++i) {
    trajectory.push_back({50.0 + 0.1 * i, pose});
    pose = pose * motion;
  }
  return trajectory;
}

TEST(FindClosestIndex, ReturnsExactHitsAndClosestEntries) {
  const std::vector<double> list{0.0, 1.0, 2.0, 3.0, 4.0};
  EXPECT_EQ(find_closest_index(list, 3.0), 3U);
  EXPECT_EQ(find_closest_index(list, 2.9), 3U);
  EXPECT_EQ(find_closest_index(list, 1.1), 1U);
  EXPECT_EQ(find_closest_index(list, -7.0), 0U);
  EXPECT_EQ(find_closest_index(list, 9.0), 4U);
}

TEST(FindClosestIndex, TiesGoToTheEntryTheBinarySearchVisitsFirst) {
  // Traced by hand through evaluate_rpe.py's loop: [0,1,2,3] at 1.5 visits index 2 before 1;
  // [0,2] at 1 starts from index 0 and never replaces it with the equally close index 1.
  EXPECT_EQ(find_closest_index(std::vector<double>{0.0, 1.0, 2.0, 3.0}, 1.5), 2U);
  EXPECT_EQ(find_closest_index(std::vector<double>{0.0, 2.0}, 1.0), 0U);
}

TEST(ComputeRpe, IdenticalMotionHasZeroError) {
  const Trajectory gt = straight_line(40, 0.05, 2.0 * kDegree);
  const RpeResult result = compute_rpe(gt, gt, {1.0, DeltaUnit::frames});
  EXPECT_LT(result.translation.max, 1e-12);
  EXPECT_LT(result.rotation_degrees.max, 1e-5);
}

TEST(ComputeRpe, FrameDeltaDropsThePairEndingAtTheLastPose) {
  // evaluate_rpe.py keeps (i, j) only when j is not the last index: 40 poses give 38 pairs.
  const Trajectory gt = straight_line(40, 0.05);
  const RpeResult result = compute_rpe(gt, gt, {1.0, DeltaUnit::frames});
  EXPECT_EQ(result.translation.pairs, 38U);
  EXPECT_EQ(result.rotation_degrees.pairs, 38U);
  EXPECT_EQ(result.errors.front().est_timestamp_0, gt[0].timestamp);
  EXPECT_EQ(result.errors.front().est_timestamp_1, gt[1].timestamp);
}

TEST(ComputeRpe, SecondsDeltaPairsPosesOneSecondApart) {
  const Trajectory gt = straight_line(40, 0.05);  // 10 Hz: j = i + 10
  const RpeResult result = compute_rpe(gt, gt, {1.0, DeltaUnit::seconds});
  EXPECT_DOUBLE_EQ(result.errors.front().est_timestamp_1, gt[10].timestamp);
  // For i >= 29 the closest stamp to t_i + 1 s is the last one, and those pairs are dropped.
  EXPECT_EQ(result.translation.pairs, 29U);
}

TEST(ComputeRpe, MeasuresAKnownDriftPerFrameAndPerSecond) {
  const Trajectory gt = straight_line(40, 0.10);
  const Trajectory estimate = straight_line(40, 0.11, 0.5 * kDegree);
  const RpeResult per_frame = compute_rpe(gt, estimate, {1.0, DeltaUnit::frames});
  // The relative motions differ by 1 cm and a 0.5 degree turn about z.
  EXPECT_NEAR(per_frame.translation.mean, 0.01, 1e-4);
  EXPECT_NEAR(per_frame.rotation_degrees.mean, 0.5, 1e-9);
  EXPECT_NEAR(per_frame.rotation_degrees.std, 0.0, 1e-9);
  const RpeResult per_second = compute_rpe(gt, estimate, {1.0, DeltaUnit::seconds});
  EXPECT_NEAR(per_second.rotation_degrees.mean, 5.0, 1e-9);
}

TEST(ComputeRpe, ScaleIsAppliedToTheEstimateRelativeTranslation) {
  const Trajectory gt = straight_line(30, 0.10);
  const Trajectory estimate = straight_line(30, 0.05);
  RpeOptions options{1.0, DeltaUnit::frames};
  EXPECT_NEAR(compute_rpe(gt, estimate, options).translation.mean, 0.05, 1e-12);
  options.scale = 2.0;
  EXPECT_LT(compute_rpe(gt, estimate, options).translation.max, 1e-12);
}

TEST(ComputeRpe, PairsWithoutNearbyGroundTruthAreSkipped) {
  const Trajectory gt = straight_line(40, 0.05);  // 10 Hz: a stamp may be up to 0.2 s off
  Trajectory estimate = gt;
  estimate[5].timestamp += 0.03;                                    // still matched
  estimate.push_back({gt.back().timestamp + 5.0, gt.back().pose});  // far past the gt end
  estimate.push_back({gt.back().timestamp + 6.0, gt.back().pose});
  const RpeResult result = compute_rpe(gt, estimate, {1.0, DeltaUnit::frames});
  // 42 poses: pairs (i, i+1) for i < 40; (39, 40) has no ground truth for its end.
  EXPECT_EQ(result.translation.pairs, 39U);
}

TEST(ComputeRpe, DisjointTrajectoriesAreAnError) {
  const Trajectory gt = straight_line(20, 0.05);
  Trajectory estimate = gt;
  for (auto& pose : estimate) {
    pose.timestamp += 100.0;
  }
  EXPECT_THROW(compute_rpe(gt, estimate, {}), Error);
}

TEST(ParseDeltaUnit, AcceptsSAndF) {
  EXPECT_EQ(parse_delta_unit("s"), DeltaUnit::seconds);
  EXPECT_EQ(parse_delta_unit("f"), DeltaUnit::frames);
  EXPECT_EQ(delta_unit_name(DeltaUnit::frames), "f");
  EXPECT_THROW(parse_delta_unit("m"), Error);
}

}  // namespace
}  // namespace stillslam
