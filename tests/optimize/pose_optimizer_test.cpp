#include "stillslam/optimize/pose_optimizer.hpp"

#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "optimize/synthetic_scene.hpp"

namespace stillslam {
namespace {

struct PoseScenario {
  SE3 true_T_camera_world;
  SE3 initial_T_camera_world;
  std::vector<PoseObservation> observations;
  std::vector<bool> is_gross_outlier;
};

PoseScenario make_pose_scenario(int count, double outlier_fraction, double stereo_fraction,
                                std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> octave(0, 3);
  std::uniform_real_distribution<double> gross_magnitude(15.0, 40.0);
  PoseScenario scenario;
  scenario.true_T_camera_world = test::synthetic_keyframe_pose(3, 0.2);
  scenario.initial_T_camera_world = test::perturb(scenario.true_T_camera_world, 0.05, 0.035, rng);
  const PinholeCamera camera = test::synthetic_camera();
  while (static_cast<int>(scenario.observations.size()) < count) {
    const Eigen::Vector3d point =
        scenario.true_T_camera_world.inverse() * test::synthetic_point(rng, -1.5, 1.5);
    const bool stereo = unit(rng) < stereo_fraction;
    auto measurement = test::observe(camera, test::kSyntheticBf, scenario.true_T_camera_world,
                                     point, stereo, octave(rng), rng);
    if (!measurement) {
      continue;
    }
    const bool gross = unit(rng) < outlier_fraction;
    if (gross) {
      test::make_gross_outlier(*measurement, gross_magnitude(rng), rng);
    }
    scenario.observations.push_back({point, *measurement, false});
    scenario.is_gross_outlier.push_back(gross);
  }
  return scenario;
}

double translation_error(const SE3& a, const SE3& b) {
  return (a.inverse().translation() - b.inverse().translation()).norm();
}

double rotation_error(const SE3& a, const SE3& b) {
  return (a.inverse() * b).rotation_angle();
}

void expect_recovers_pose_and_flags_outliers(double stereo_fraction, double max_translation_error,
                                             double max_rotation_error) {
  PoseScenario scenario = make_pose_scenario(200, 0.2, stereo_fraction, 21);
  const PoseOptimizationResult result =
      optimize_pose(scenario.initial_T_camera_world, test::synthetic_camera(), test::kSyntheticBf,
                    scenario.observations);

  EXPECT_GT(translation_error(scenario.initial_T_camera_world, scenario.true_T_camera_world), 0.03);
  EXPECT_LT(translation_error(result.T_camera_world, scenario.true_T_camera_world),
            max_translation_error);
  EXPECT_LT(rotation_error(result.T_camera_world, scenario.true_T_camera_world),
            max_rotation_error);

  int gross = 0;
  int gross_flagged = 0;
  int good = 0;
  int good_kept = 0;
  int inliers = 0;
  for (std::size_t i = 0; i < scenario.observations.size(); ++i) {
    const bool flagged = scenario.observations[i].is_outlier;
    inliers += flagged ? 0 : 1;
    if (scenario.is_gross_outlier[i]) {
      ++gross;
      gross_flagged += flagged ? 1 : 0;
    } else {
      ++good;
      good_kept += flagged ? 0 : 1;
    }
  }
  EXPECT_GT(gross, 25);
  EXPECT_EQ(gross_flagged, gross);
  // A 95 % chi-square test rejects about 5 % of true inliers by chance.
  EXPECT_GT(good_kept, 0.88 * good);
  EXPECT_EQ(result.inlier_count, inliers);
  EXPECT_EQ(result.rounds_run, 4);
}

TEST(PoseOptimizer, RecoversStereoPoseAndFlagsGrossOutliers) {
  expect_recovers_pose_and_flags_outliers(1.0, 0.005, 0.1 * std::numbers::pi / 180.0);
}

TEST(PoseOptimizer, RecoversMonocularPoseAndFlagsGrossOutliers) {
  // Without u_right the distance along the optical axis rests on perspective alone, and a
  // sideways shift trades against a rotation (the bas-relief ambiguity).
  expect_recovers_pose_and_flags_outliers(0.0, 0.01, 0.2 * std::numbers::pi / 180.0);
}

TEST(PoseOptimizer, ReachesTheOptimumItReachesFromTheTruth) {
  PoseScenario from_perturbed = make_pose_scenario(200, 0.2, 0.0, 21);
  PoseScenario from_truth = from_perturbed;
  const auto a = optimize_pose(from_perturbed.initial_T_camera_world, test::synthetic_camera(),
                               test::kSyntheticBf, from_perturbed.observations);
  const auto b = optimize_pose(from_truth.true_T_camera_world, test::synthetic_camera(),
                               test::kSyntheticBf, from_truth.observations);
  EXPECT_LT((a.T_camera_world.matrix() - b.T_camera_world.matrix()).norm(), 1e-7);
  EXPECT_EQ(a.inlier_count, b.inlier_count);
}

TEST(PoseOptimizer, RecoversExactMeasurementsExactly) {
  PoseScenario scenario = make_pose_scenario(100, 0.0, 0.5, 6);
  const PinholeCamera camera = test::synthetic_camera();
  for (PoseObservation& observation : scenario.observations) {
    const Eigen::Vector3d point_camera = scenario.true_T_camera_world * observation.point_world;
    observation.measurement.pixel = camera.project(point_camera);
    if (observation.measurement.u_right) {
      observation.measurement.u_right =
          observation.measurement.pixel.x() - test::kSyntheticBf / point_camera.z();
    }
  }
  const auto result = optimize_pose(scenario.initial_T_camera_world, camera, test::kSyntheticBf,
                                    scenario.observations);
  EXPECT_LT(translation_error(result.T_camera_world, scenario.true_T_camera_world), 1e-8);
  EXPECT_LT(rotation_error(result.T_camera_world, scenario.true_T_camera_world), 1e-9);
  EXPECT_EQ(result.inlier_count, 100);
}

TEST(PoseOptimizer, ReadmitsObservationsWronglyFlaggedOnInput) {
  PoseScenario scenario = make_pose_scenario(150, 0.0, 0.5, 4);
  for (std::size_t i = 0; i < scenario.observations.size(); i += 3) {
    scenario.observations[i].is_outlier = true;
  }
  const PoseOptimizationResult result =
      optimize_pose(scenario.initial_T_camera_world, test::synthetic_camera(), test::kSyntheticBf,
                    scenario.observations);
  int readmitted = 0;
  for (std::size_t i = 0; i < scenario.observations.size(); i += 3) {
    readmitted += scenario.observations[i].is_outlier ? 0 : 1;
  }
  EXPECT_GT(readmitted, 0.88 * 50);
  EXPECT_LT(translation_error(result.T_camera_world, scenario.true_T_camera_world), 0.005);
}

TEST(PoseOptimizer, MarksPointsBehindTheCameraAsOutliers) {
  PoseScenario scenario = make_pose_scenario(60, 0.0, 1.0, 8);
  PoseObservation behind = scenario.observations.front();
  behind.point_world = scenario.true_T_camera_world.inverse() * Eigen::Vector3d(0.1, 0.2, -2.0);
  scenario.observations.push_back(behind);
  const PoseOptimizationResult result =
      optimize_pose(scenario.initial_T_camera_world, test::synthetic_camera(), test::kSyntheticBf,
                    scenario.observations);
  EXPECT_TRUE(scenario.observations.back().is_outlier);
  EXPECT_LT(translation_error(result.T_camera_world, scenario.true_T_camera_world), 0.01);
}

TEST(PoseOptimizer, LeavesThePoseAloneWithTooFewObservations) {
  PoseScenario scenario = make_pose_scenario(2, 0.0, 1.0, 2);
  const PoseOptimizationResult result =
      optimize_pose(scenario.initial_T_camera_world, test::synthetic_camera(), test::kSyntheticBf,
                    scenario.observations);
  EXPECT_EQ(result.T_camera_world.matrix(), scenario.initial_T_camera_world.matrix());
  EXPECT_EQ(result.rounds_run, 0);
  EXPECT_EQ(result.inlier_count, 2);
}

TEST(PoseOptimizer, IsDeterministic) {
  PoseScenario first = make_pose_scenario(120, 0.2, 0.6, 13);
  PoseScenario second = first;
  const auto a = optimize_pose(first.initial_T_camera_world, test::synthetic_camera(),
                               test::kSyntheticBf, first.observations);
  const auto b = optimize_pose(second.initial_T_camera_world, test::synthetic_camera(),
                               test::kSyntheticBf, second.observations);
  EXPECT_EQ(a.T_camera_world.matrix(), b.T_camera_world.matrix());
  for (std::size_t i = 0; i < first.observations.size(); ++i) {
    EXPECT_EQ(first.observations[i].is_outlier, second.observations[i].is_outlier);
  }
}

}  // namespace
}  // namespace stillslam
