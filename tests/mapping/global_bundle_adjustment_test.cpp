// Global bundle adjustment of a whole map: in step it pulls disturbed keyframes and landmarks
// back onto their measurements; in the background its solution is applied later, moving the
// keyframes and landmarks made meanwhile along with their parent / reference keyframe.
#include "stillslam/mapping/global_bundle_adjustment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "stillslam/geometry/so3.hpp"
#include "stillslam/loop/background_global_adjustment.hpp"

namespace stillslam {
namespace {

constexpr double kBf = 40.0;

// Landmarks on a wavy wall 3 m ahead of the first camera.
std::vector<Eigen::Vector3d> wall_points() {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 8; ++j) {
      const double x = -1.2 + 0.25 * i;
      const double y = -0.8 + 0.22 * j;
      points.emplace_back(x, y, 3.0 + 0.2 * std::sin(3.0 * x) + 0.1 * y);
    }
  }
  return points;
}

// A frame at `pose_cw` measuring every point exactly (RGB-D: pixel, depth, virtual right u).
Frame measuring_frame(std::uint64_t id, const SE3& pose_cw,
                      const std::vector<Eigen::Vector3d>& world,
                      const std::shared_ptr<const CameraRig>& rig) {
  FeatureObservations observations;
  for (const Eigen::Vector3d& point : world) {
    const Eigen::Vector3d in_camera = pose_cw * point;
    const Eigen::Vector2d pixel = rig->camera.project(in_camera);
    const cv::KeyPoint keypoint(static_cast<float>(pixel.x()), static_cast<float>(pixel.y()), 31.0F,
                                0.0F, 0.0F, 0);
    observations.features.keypoints.push_back(keypoint);
    observations.features.undistorted.push_back(keypoint.pt);
    observations.depth.push_back(static_cast<float>(in_camera.z()));
    observations.u_right.push_back(static_cast<float>(pixel.x() - kBf / in_camera.z()));
  }
  observations.features.descriptors = cv::Mat::zeros(static_cast<int>(world.size()), 32, CV_8U);
  Frame frame(id, static_cast<double>(id), rig, std::move(observations));
  frame.set_pose(pose_cw);
  return frame;
}

struct WallMap {
  Map map;
  std::shared_ptr<CameraRig> rig = std::make_shared<CameraRig>();
  std::vector<Eigen::Vector3d> world = wall_points();
  std::vector<SE3> true_poses;  // T_camera_world of each keyframe
  std::vector<KeyFrame*> keyframes;
  std::vector<MapPoint*> points;
};

// Four keyframes in a chain (each the parent of the next) that all see every landmark, with the
// keyframes after the first and every landmark moved off their measurements.
std::unique_ptr<WallMap> disturbed_wall_map() {
  auto wall = std::make_unique<WallMap>();
  wall->rig->camera = PinholeCamera(500, 500, 320, 240, 640, 480);
  wall->rig->bf = kBf;
  for (int k = 0; k < 4; ++k) {
    const SE3 pose_wc(so3_exp(Eigen::Vector3d(0.0, 0.03 * k, 0.0)),
                      Eigen::Vector3d(0.15 * k, 0.0, 0.05 * k));
    wall->true_poses.push_back(pose_wc.inverse());
    KeyFrame* keyframe = wall->map.create_keyframe(measuring_frame(
        static_cast<std::uint64_t>(k), wall->true_poses.back(), wall->world, wall->rig));
    if (k > 0) {
      keyframe->change_parent(wall->keyframes.back());
    }
    wall->keyframes.push_back(keyframe);
  }
  for (std::size_t p = 0; p < wall->world.size(); ++p) {
    const double wiggle = 0.03 * std::sin(1.7 * static_cast<double>(p));
    MapPoint* point = wall->map.create_point(
        wall->world[p] + Eigen::Vector3d(wiggle, -wiggle, 2.0 * wiggle), wall->keyframes[0], 0);
    for (KeyFrame* keyframe : wall->keyframes) {
      point->add_observation(keyframe, p);
      keyframe->set_landmark(p, point);
    }
    wall->points.push_back(point);
  }
  for (int k = 1; k < 4; ++k) {
    const SE3 nudge(so3_exp(Eigen::Vector3d(0.004 * k, -0.003, 0.002)),
                    Eigen::Vector3d(0.02, -0.015 * k, 0.01));
    wall->keyframes[k]->set_pose(nudge * wall->true_poses[k]);
  }
  return wall;
}

// One robust pass, long enough to converge on this small map.
BundleAdjustmentOptions converging_options() {
  BundleAdjustmentOptions options;
  options.first_pass_iterations = 30;
  options.second_pass = false;
  return options;
}

double worst_keyframe_error(const WallMap& wall) {
  double worst = 0.0;
  for (std::size_t k = 0; k < wall.keyframes.size(); ++k) {
    const SE3 error = wall.keyframes[k]->pose() * wall.true_poses[k].inverse();
    worst = std::max(worst, error.translation().norm());
  }
  return worst;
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
