// Global bundle adjustment of a whole map: in step it pulls disturbed keyframes and landmarks
// back onto their measurements; in the background its solution is applied later, moving the
// keyframes and landmarks made meanwhile along with their parent / reference keyframe.
#include "stillslam/mapping/global_bundle_adjustment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "mapping/wall_map.hpp"
#include "stillslam/geometry/so3.hpp"
#include "stillslam/loop/background_global_adjustment.hpp"

namespace stillslam {
namespace {

using test::disturbed_wall_map;
using test::measuring_frame;
using test::WallMap;

// One robust pass, long enough to converge on this small map.
BundleAdjustmentOptions converging_options() {
  BundleAdjustmentOptions options;
  options.first_pass_iterations = 30;
  options.second_pass = false;
  return options;
}

TEST(GlobalBundleAdjustment, InStepPullsTheDisturbedMapBackOntoItsMeasurements) {
  auto wall = disturbed_wall_map();
  ASSERT_GT(worst_keyframe_error(*wall), 0.02);
  const BundleAdjustmentOptions options = converging_options();
  const GlobalBundleAdjustmentReport report = adjust_whole_map(wall->map, options);
  EXPECT_EQ(report.keyframes, 4U);
  EXPECT_EQ(report.points, wall->world.size());
  EXPECT_EQ(report.observations, 4 * wall->world.size());
  EXPECT_LT(report.final_cost, 1e-3 * report.initial_cost);
  EXPECT_LT(worst_keyframe_error(*wall), 1e-3);
  for (std::size_t p = 0; p < wall->points.size(); ++p) {
    EXPECT_LT((wall->points[p]->position() - wall->world[p]).norm(), 1e-3) << "point " << p;
  }
}

TEST(GlobalBundleAdjustment, InTheBackgroundMovesWhatWasMadeMeanwhileWithItsParent) {
  auto wall = disturbed_wall_map();
  const BundleAdjustmentOptions options = converging_options();
  BackgroundGlobalAdjustment background(wall->map, options);
  EXPECT_FALSE(background.take_result().has_value());
  background.request();
  background.wait_until_idle();
  std::optional<SolvedWholeMap> solved = background.take_result();
  ASSERT_TRUE(solved.has_value());
  EXPECT_EQ(background.solves_finished(), 1);
  EXPECT_FALSE(background.take_result().has_value()) << "a result is taken once";
  EXPECT_GT(worst_keyframe_error(*wall), 0.02) << "the map waits until the result is applied";

  // While it solved, tracking made a keyframe hanging from the last one, and mapping a
  // landmark in it.
  KeyFrame* parent = wall->keyframes.back();
  const SE3 child_from_parent(so3_exp(Eigen::Vector3d(0.0, 0.02, 0.0)),
                              Eigen::Vector3d(-0.1, 0.0, 0.0));
  KeyFrame* child = wall->map.create_keyframe(
      measuring_frame(4, child_from_parent * parent->pose(), wall->world, wall->rig));
  child->change_parent(parent);
  const Eigen::Vector3d seen_by_child(0.1, -0.2, 2.5);  // in the child's camera
  MapPoint* late = wall->map.create_point(child->pose_inverse() * seen_by_child, child, 4);

  apply_whole_map_solution(wall->map, solved->solution);
  EXPECT_LT(worst_keyframe_error(*wall), 1e-3);
  const SE3 relative = child->pose() * parent->pose_inverse();
  EXPECT_LT((relative.translation() - child_from_parent.translation()).norm(), 1e-9);
  EXPECT_LT(relative.rotation().angularDistance(child_from_parent.rotation()), 1e-9);
  EXPECT_LT((child->pose() * late->position() - seen_by_child).norm(), 1e-9);
}

TEST(GlobalBundleAdjustment, ANewRequestMakesTheSolveInFlightStale) {
  auto wall = disturbed_wall_map();
  const BundleAdjustmentOptions options = converging_options();
  BackgroundGlobalAdjustment background(wall->map, options);
  background.request();
  background.request();  // before, during or after the first solve: only one result survives
  background.wait_until_idle();
  EXPECT_TRUE(background.take_result().has_value());
  EXPECT_EQ(background.solves_finished(), 1);
  EXPECT_LE(background.solves_aborted(), 1);  // 0 when both requests came before it woke
}

TEST(GlobalBundleAdjustment, SolvesRestartedWhileMappingChangesTheMapEndInAResultToApply) {
  // Mapping keeps changing the map (under the write lock) while solves run and restart; the last
  // request still ends in a result, and applying it brings the map back. Run under
  // ThreadSanitizer, this is also the check that the solve reads the map only under its lock.
  auto wall = disturbed_wall_map();
  BackgroundGlobalAdjustment background(wall->map, converging_options());
  for (int round = 0; round < 20; ++round) {
    background.request();
    const auto lock = wall->map.write_lock();
    KeyFrame* keyframe = wall->keyframes[1 + static_cast<std::size_t>(round) % 3];
    keyframe->set_pose(SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.001, 0.0, 0.0)) *
                       keyframe->pose());
  }
  background.wait_until_idle();
  std::optional<SolvedWholeMap> solved = background.take_result();
  ASSERT_TRUE(solved.has_value());
  EXPECT_GE(background.solves_finished(), 1);
  const auto lock = wall->map.write_lock();
  apply_whole_map_solution(wall->map, solved->solution);
  EXPECT_LT(worst_keyframe_error(*wall), 1e-3);
}

}  // namespace
}  // namespace stillslam
