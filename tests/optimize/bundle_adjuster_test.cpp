#include "stillslam/optimize/bundle_adjuster.hpp"

#include <atomic>
#include <cmath>
#include <iostream>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include "optimize/synthetic_scene.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

// RMS of the whitened residual per coordinate over the observations not in `excluded`, at the
// problem's current estimate: about 1 when the geometry explains the measurements to noise level.
double whitened_rms(const BundleProblem& problem, const std::set<std::size_t>& excluded) {
  const ProjectionIntrinsics intrinsics(problem.camera, problem.bf);
  double sum = 0.0;
  int coordinates = 0;
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    if (excluded.contains(i)) {
      continue;
    }
    const BundleObservation& observation = problem.observations[i];
    const Eigen::Vector3d point_camera =
        problem.keyframes[observation.keyframe_index].T_camera_world *
        problem.points[observation.point_index].position_world;
    sum += reprojection_chi2(intrinsics, point_camera, observation.measurement).value_or(1e6);
    coordinates += observation.measurement.dimension();
  }
  return std::sqrt(sum / coordinates);
}

double max_camera_centre_error(const test::SyntheticBundle& bundle) {
  double worst = 0.0;
  for (std::size_t k = 0; k < bundle.true_T_camera_world.size(); ++k) {
    const Eigen::Vector3d estimated =
        bundle.problem.keyframes[k].T_camera_world.inverse().translation();
    const Eigen::Vector3d truth = bundle.true_T_camera_world[k].inverse().translation();
    worst = std::max(worst, (estimated - truth).norm());
  }
  return worst;
}

double max_rotation_error(const test::SyntheticBundle& bundle) {
  double worst = 0.0;
  for (std::size_t k = 0; k < bundle.true_T_camera_world.size(); ++k) {
    worst = std::max(worst, (bundle.problem.keyframes[k].T_camera_world.inverse() *
                             bundle.true_T_camera_world[k])
                                .rotation_angle());
  }
  return worst;
}

std::set<std::size_t> as_set(const std::vector<std::size_t>& indices) {
  return {indices.begin(), indices.end()};
}

TEST(BundleAdjuster, RecoversASyntheticSceneToNoiseLevel) {
  test::SyntheticBundleSpec spec;
  test::SyntheticBundle bundle = test::make_synthetic_bundle(spec);
  ASSERT_EQ(bundle.problem.points.size(), 300u);
  const SE3 first_before = bundle.problem.keyframes[0].T_camera_world;
  const double rms_before = whitened_rms(bundle.problem, {});
  const double centre_error_before = max_camera_centre_error(bundle);

  const BundleAdjustmentResult result = bundle_adjust(bundle.problem);

  const double rms_after = whitened_rms(bundle.problem, as_set(result.outlier_observations));
  std::cout << "[ bundle ] " << bundle.problem.observations.size() << " observations, whitened RMS "
            << rms_before << " -> " << rms_after << ", worst camera centre error "
            << centre_error_before << " m -> " << max_camera_centre_error(bundle)
            << " m, worst rotation error " << max_rotation_error(bundle) * 180.0 / std::numbers::pi
            << " deg, " << result.outlier_observations.size() << " outliers, " << result.iterations
            << " iterations\n";
  EXPECT_GT(rms_before, 10.0);
  EXPECT_LT(rms_after, 1.1);
  EXPECT_GT(centre_error_before, 0.04);
  // What 1-1.7 px noise leaves of 300 points at 1-3.5 m (the exact-measurement test below shows
  // the optimiser itself loses nothing).
  EXPECT_LT(max_camera_centre_error(bundle), 0.01);
  EXPECT_LT(max_rotation_error(bundle), 0.25 * std::numbers::pi / 180.0);
  EXPECT_EQ(bundle.problem.keyframes[0].T_camera_world.matrix(), first_before.matrix());
  EXPECT_FALSE(result.aborted);
  EXPECT_LT(result.final_cost, result.initial_cost);
  // Pure Gaussian noise: only the chance rejections of a 95 % test.
  EXPECT_LT(result.outlier_observations.size(), 0.08 * bundle.problem.observations.size());
}

TEST(BundleAdjuster, RecoversExactMeasurementsExactly) {
  test::SyntheticBundleSpec spec;
  spec.noise_scale = 0.0;
  test::SyntheticBundle bundle = test::make_synthetic_bundle(spec);
  const BundleAdjustmentResult result = bundle_adjust(bundle.problem);
  EXPECT_LT(max_camera_centre_error(bundle), 1e-6);
  EXPECT_LT(max_rotation_error(bundle), 1e-6);
  EXPECT_TRUE(result.outlier_observations.empty());
  EXPECT_LT(whitened_rms(bundle.problem, {}), 1e-4);
}

TEST(BundleAdjuster, ReachesTheOptimumItReachesFromTheTruth) {
  test::SyntheticBundle from_perturbed = test::make_synthetic_bundle({});
  test::SyntheticBundle from_truth = from_perturbed;
  for (std::size_t k = 0; k < from_truth.problem.keyframes.size(); ++k) {
    from_truth.problem.keyframes[k].T_camera_world = from_truth.true_T_camera_world[k];
  }
  for (std::size_t p = 0; p < from_truth.problem.points.size(); ++p) {
    from_truth.problem.points[p].position_world = from_truth.true_points[p];
  }
  bundle_adjust(from_perturbed.problem);
  bundle_adjust(from_truth.problem);
  for (std::size_t k = 0; k < from_truth.problem.keyframes.size(); ++k) {
    EXPECT_LT((from_perturbed.problem.keyframes[k].T_camera_world.matrix() -
               from_truth.problem.keyframes[k].T_camera_world.matrix())
                  .norm(),
              1e-5)
        << "keyframe " << k;
  }
}

TEST(BundleAdjuster, ReportsGrossOutlierObservations) {
  test::SyntheticBundleSpec spec;
  spec.gross_outlier_fraction = 0.05;
  spec.seed = 17;
  test::SyntheticBundle bundle = test::make_synthetic_bundle(spec);

  const BundleAdjustmentResult result = bundle_adjust(bundle.problem);

  const std::set<std::size_t> reported = as_set(result.outlier_observations);
  int gross = 0;
  int false_alarms = 0;
  for (std::size_t i = 0; i < bundle.is_gross_outlier.size(); ++i) {
    if (bundle.is_gross_outlier[i]) {
      ++gross;
      EXPECT_TRUE(reported.contains(i)) << "gross outlier " << i << " not reported";
    } else if (reported.contains(i)) {
      ++false_alarms;
    }
  }
  EXPECT_GT(gross, 50);
  EXPECT_LT(false_alarms, 0.08 * (bundle.is_gross_outlier.size() - gross));
  EXPECT_LT(max_camera_centre_error(bundle), 0.01);
  EXPECT_LT(whitened_rms(bundle.problem, reported), 1.1);
}

TEST(BundleAdjuster, ReportsObservationsOfPointsBehindTheCamera) {
  test::SyntheticBundle bundle = test::make_synthetic_bundle({});
  // A fixed point 2 m behind keyframe 3, observed there at the image centre.
  const SE3& T_camera_world = bundle.true_T_camera_world[3];
  bundle.problem.points.push_back(
      {999, T_camera_world.inverse() * Eigen::Vector3d(0.0, 0.0, -2.0), true});
  KeypointMeasurement measurement;
  measurement.pixel = {319.5, 239.5};
  bundle.problem.observations.push_back({3, bundle.problem.points.size() - 1, measurement});

  const BundleAdjustmentResult result = bundle_adjust(bundle.problem);

  EXPECT_TRUE(as_set(result.outlier_observations).contains(bundle.problem.observations.size() - 1));
  EXPECT_LT(max_camera_centre_error(bundle), 0.01);
}

TEST(BundleAdjuster, StopFlagAbortsBeforeAnyStep) {
  test::SyntheticBundle bundle = test::make_synthetic_bundle({});
  const BundleProblem before = bundle.problem;
  std::atomic<bool> stop{true};
  BundleAdjustmentOptions options;
  options.stop_flag = &stop;

  const BundleAdjustmentResult result = bundle_adjust(bundle.problem, options);

  EXPECT_TRUE(result.aborted);
  EXPECT_EQ(result.iterations, 0);
  for (std::size_t k = 0; k < before.keyframes.size(); ++k) {
    // Unchanged up to the round trip through the 7-number parameter block.
    EXPECT_LT((bundle.problem.keyframes[k].T_camera_world.matrix() -
               before.keyframes[k].T_camera_world.matrix())
                  .norm(),
              1e-14);
  }
  for (std::size_t p = 0; p < before.points.size(); ++p) {
    EXPECT_EQ(bundle.problem.points[p].position_world, before.points[p].position_world);
  }
}

TEST(BundleAdjuster, UnsetStopFlagChangesNothing) {
  test::SyntheticBundle with_flag = test::make_synthetic_bundle({});
  test::SyntheticBundle without_flag = with_flag;
  std::atomic<bool> stop{false};
  BundleAdjustmentOptions options;
  options.stop_flag = &stop;
  const BundleAdjustmentResult a = bundle_adjust(with_flag.problem, options);
  const BundleAdjustmentResult b = bundle_adjust(without_flag.problem);
  EXPECT_FALSE(a.aborted);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.outlier_observations, b.outlier_observations);
  for (std::size_t k = 0; k < with_flag.problem.keyframes.size(); ++k) {
    // Single-threaded Ceres: bit-for-bit the same.
    EXPECT_EQ(with_flag.problem.keyframes[k].T_camera_world.matrix(),
              without_flag.problem.keyframes[k].T_camera_world.matrix());
  }
}

TEST(BundleAdjuster, SparseAndDenseSchurAgree) {
  test::SyntheticBundle dense = test::make_synthetic_bundle({});
  test::SyntheticBundle sparse = dense;
  BundleAdjustmentOptions options;
  options.linear_solver = BundleLinearSolver::dense_schur;
  bundle_adjust(dense.problem, options);
  options.linear_solver = BundleLinearSolver::sparse_schur;
  bundle_adjust(sparse.problem, options);
  for (std::size_t k = 0; k < dense.problem.keyframes.size(); ++k) {
    EXPECT_LT((dense.problem.keyframes[k].T_camera_world.matrix() -
               sparse.problem.keyframes[k].T_camera_world.matrix())
                  .norm(),
              1e-6);
  }
}

TEST(BundleAdjuster, GlobalBundleAdjustmentFixesOnlyTheFirstKeyframe) {
  test::SyntheticBundle bundle = test::make_synthetic_bundle({});
  for (BundleKeyframe& keyframe : bundle.problem.keyframes) {
    keyframe.fixed = true;  // overridden by the global BA
  }
  const SE3 first_before = bundle.problem.keyframes[0].T_camera_world;
  const BundleAdjustmentResult result = global_bundle_adjust(bundle.problem);
  EXPECT_TRUE(bundle.problem.keyframes[0].fixed);
  EXPECT_FALSE(bundle.problem.keyframes[1].fixed);
  EXPECT_EQ(bundle.problem.keyframes[0].T_camera_world.matrix(), first_before.matrix());
  EXPECT_LT(max_camera_centre_error(bundle), 0.01);
  EXPECT_GT(result.iterations, 0);
}

TEST(BundleAdjuster, FixedKeyframesAndPointsStayPut) {
  test::SyntheticBundle bundle = test::make_synthetic_bundle({});
  bundle.problem.keyframes[2].fixed = true;
  bundle.problem.points[5].fixed = true;
  const BundleProblem before = bundle.problem;
  bundle_adjust(bundle.problem);
  EXPECT_EQ(bundle.problem.keyframes[2].T_camera_world.matrix(),
            before.keyframes[2].T_camera_world.matrix());
  EXPECT_EQ(bundle.problem.points[5].position_world, before.points[5].position_world);
  EXPECT_NE(bundle.problem.points[6].position_world, before.points[6].position_world);
}

TEST(BundleAdjuster, RejectsObservationsOfMissingKeyframesOrPoints) {
  test::SyntheticBundle bundle = test::make_synthetic_bundle({});
  BundleProblem bad_keyframe = bundle.problem;
  bad_keyframe.observations[4].keyframe_index = 99;
  EXPECT_THROW(bundle_adjust(bad_keyframe), Error);
  BundleProblem bad_point = bundle.problem;
  bad_point.observations[4].point_index = 100000;
  EXPECT_THROW(bundle_adjust(bad_point), Error);
  BundleProblem no_bf = bundle.problem;
  no_bf.bf = 0.0;
  EXPECT_THROW(bundle_adjust(no_bf), Error);
}

}  // namespace
}  // namespace stillslam
