// Point-line pose optimisation (YPL-SLAM eqs 8-12): the line residual's analytic Jacobian
// against finite differences on the SE(3) manifold, a pose solved from lines alone, and the
// weights of eqs 11-12 against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include <ceres/ceres.h>

#include "optimize/ceres_point_line_scheme.hpp"
#include "optimize/synthetic_scene.hpp"
#include "stillslam/optimize/point_line_pose_solver.hpp"
#include "stillslam/optimize/reprojection_cost.hpp"

namespace stillslam {
namespace {

// A line observed from `T_camera_world` (test::observe_segment), as a pose-solve observation.
std::optional<LineObservation> observe_line(const PinholeCamera& camera, const SE3& T_camera_world,
                                            const LineSegment3d& segment, double noise_px,
                                            std::mt19937& rng) {
  const auto measurement = test::observe_segment(camera, T_camera_world, segment, noise_px, rng);
  if (!measurement) {
    return std::nullopt;
  }
  LineObservation observation;
  observation.line_world = segment.line();
  observation.measurement = *measurement;
  return observation;
}

LineSegment3d random_segment(std::mt19937& rng) {
  return test::random_segment(rng);
}

// `count` random segments seen from `T_camera_world` with `noise_px` of noise, none of them wrong.
std::vector<LineObservation> observed_lines(const PinholeCamera& camera, const SE3& T_camera_world,
                                            std::size_t count, double noise_px, std::mt19937& rng) {
  std::vector<LineObservation> lines;
  while (lines.size() < count) {
    if (auto observation =
            observe_line(camera, T_camera_world, random_segment(rng), noise_px, rng)) {
      lines.push_back(*observation);
    }
  }
  return lines;
}

// A wrong match: the observed segment moved `shift` pixels sideways.
void move_sideways(LineObservation& observation, double shift) {
  LineMeasurement& measurement = observation.measurement;
  const Eigen::Vector2d direction = (measurement.end - measurement.start).normalized();
  const Eigen::Vector2d normal(-direction.y(), direction.x());
  measurement.start += shift * normal;
  measurement.end += shift * normal;
}

TEST(LineReprojectionCost, AnalyticJacobianMatchesFiniteDifferencesOnTheManifold) {
  const PinholeCamera camera = test::synthetic_camera();
  std::mt19937 rng(31);
  const SE3 pose = test::synthetic_keyframe_pose(2, 0.2);
  int tested = 0;
  while (tested < 20) {
    const auto observation = observe_line(camera, pose, random_segment(rng), 1.0, rng);
    if (!observation) {
      continue;
    }
    const LineReprojectionCost cost(camera, observation->line_world, observation->measurement);
    const Se3Parameters x = to_parameters(pose);
    const double* parameters[] = {x.data()};
    Eigen::Vector2d residual;
    Eigen::Matrix<double, 2, kSe3AmbientSize, Eigen::RowMajor> analytic;
    double* jacobians[] = {analytic.data()};
    ASSERT_TRUE(cost.Evaluate(parameters, residual.data(), jacobians));
    const Se3Manifold manifold;
    constexpr double kStep = 1e-6;
    for (int k = 0; k < kSe3TangentSize; ++k) {
      Vector6d delta = Vector6d::Zero();
      delta(k) = kStep;
      Se3Parameters plus;
      Se3Parameters minus;
      manifold.Plus(x.data(), delta.data(), plus.data());
      delta(k) = -kStep;
      manifold.Plus(x.data(), delta.data(), minus.data());
      Eigen::Vector2d r_plus;
      Eigen::Vector2d r_minus;
      const double* p_plus[] = {plus.data()};
      const double* p_minus[] = {minus.data()};
      ASSERT_TRUE(cost.Evaluate(p_plus, r_plus.data(), nullptr));
      ASSERT_TRUE(cost.Evaluate(p_minus, r_minus.data(), nullptr));
      const Eigen::Vector2d numeric = (r_plus - r_minus) / (2.0 * kStep);
      EXPECT_LT((analytic.col(k) - numeric).norm(), 1e-4 * (1.0 + numeric.norm()))
          << "tangent direction " << k;
    }
    EXPECT_EQ(analytic.col(kSe3TangentSize).norm(), 0.0);
    ++tested;
  }
}

TEST(PointLinePose, LinesAloneRecoverTheTruePoseAndFlagTheOutliers) {
  const PinholeCamera camera = test::synthetic_camera();
  std::mt19937 rng(32);
  const SE3 truth = test::synthetic_keyframe_pose(3, 0.2);
  std::vector<LineObservation> lines;
  std::vector<bool> gross;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  while (lines.size() < 40) {
    auto observation = observe_line(camera, truth, random_segment(rng), 0.7, rng);
    if (!observation) {
      continue;
    }
    const bool is_gross = unit(rng) < 0.15;
    if (is_gross) {
      move_sideways(*observation, 20.0 + 20.0 * unit(rng));
    }
    lines.push_back(*observation);
    gross.push_back(is_gross);
  }
  // 8 cm and 3 degrees off.
  const SE3 initial = test::perturb(truth, 0.08 / std::sqrt(3.0), 0.05 / std::sqrt(3.0), rng);
  ASSERT_GT((initial.inverse().translation() - truth.inverse().translation()).norm(), 0.02);
  const PointLinePoseResult result =
      optimize_pose_points_lines(initial, camera, test::kSyntheticBf, {}, lines, {0.0, 1.0});
  const double translation_error =
      (result.T_camera_world.inverse().translation() - truth.inverse().translation()).norm();
  const double rotation_error = (result.T_camera_world.inverse() * truth).rotation_angle();
  // 34-ish inlier lines of 0.7 px noise at 1.2-3.5 m: millimetre-level.
  EXPECT_LT(translation_error, 0.005);
  EXPECT_LT(rotation_error, 0.002);
  int flagged_gross = 0;
  int flagged_good = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    (gross[i] ? flagged_gross : flagged_good) += lines[i].is_outlier ? 1 : 0;
  }
  EXPECT_EQ(flagged_gross, static_cast<int>(std::count(gross.begin(), gross.end(), true)));
  // A chi-square gate at 95 % flags about 5 % of the good ones.
  EXPECT_LE(flagged_good, 5);
  EXPECT_EQ(result.line_inliers, static_cast<int>(lines.size()) - flagged_gross - flagged_good);
}

TEST(PointLinePose, PointsAndLinesTogetherBeatTheInitialGuess) {
  const PinholeCamera camera = test::synthetic_camera();
  std::mt19937 rng(33);
  const SE3 truth = test::synthetic_keyframe_pose(1, 0.2);
  std::vector<PoseObservation> points;
  while (points.size() < 15) {
    const Eigen::Vector3d point = truth.inverse() * test::synthetic_point(rng, -1.5, 1.5);
    if (auto measurement = test::observe(camera, test::kSyntheticBf, truth, point, false, 0, rng)) {
      points.push_back({point, *measurement, false});
    }
  }
  std::vector<LineObservation> lines = observed_lines(camera, truth, 15, 1.0, rng);
  const SE3 initial = test::perturb(truth, 0.03, 0.02, rng);
  const PointLinePoseResult result =
      optimize_pose_points_lines(initial, camera, test::kSyntheticBf, points, lines, {0.5, 0.5});
  const double translation_error =
      (result.T_camera_world.inverse().translation() - truth.inverse().translation()).norm();
  EXPECT_LT(translation_error, 0.01);
  EXPECT_GE(result.point_inliers, 12);
  EXPECT_GE(result.line_inliers, 12);
}

// The hand-written solve's line terms (Jacobian, weights) against Ceres on the same weighted
// least-squares problem, without kernels or outliers: both must reach the same minimum.
TEST(PointLinePose, HandWrittenSolveReachesTheMinimumCeresFinds) {
  const PinholeCamera camera = test::synthetic_camera();
  std::mt19937 rng(34);
  const SE3 truth = test::synthetic_keyframe_pose(2, 0.2);
  std::vector<PoseObservation> points;
  while (points.size() < 30) {
    const Eigen::Vector3d point = truth.inverse() * test::synthetic_point(rng, -1.5, 1.5);
    if (auto measurement = test::observe(camera, test::kSyntheticBf, truth, point,
                                         points.size() % 2 == 0, 0, rng)) {
      points.push_back({point, *measurement, false});
    }
  }
  std::vector<LineObservation> lines = observed_lines(camera, truth, 20, 1.0, rng);
  const PointLineWeights weights{0.7, 0.4};
  const SE3 initial = test::perturb(truth, 0.03, 0.02, rng);

  Se3Parameters pose = to_parameters(initial);
  ceres::Problem problem;
  problem.AddParameterBlock(pose.data(), kSe3AmbientSize, new Se3Manifold);
  const ProjectionIntrinsics intrinsics(camera, test::kSyntheticBf);
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(points.size());
  for (const PoseObservation& observation : points) {
    KeypointMeasurement measurement = observation.measurement;
    measurement.weight *= weights.point;
    positions.push_back(observation.point_world);
    problem.AddResidualBlock(make_reprojection_cost(intrinsics, measurement).release(), nullptr,
                             pose.data(), positions.back().data());
    problem.SetParameterBlockConstant(positions.back().data());
  }
  for (const LineObservation& observation : lines) {
    LineMeasurement measurement = observation.measurement;
    measurement.weight *= weights.line;
    problem.AddResidualBlock(new LineReprojectionCost(camera, observation.line_world, measurement),
                             nullptr, pose.data());
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  const SE3 reference = se3_from_parameters(pose.data());

  PointLinePoseSettings settings;
  settings.pose.rounds = 1;
  settings.pose.robust_rounds = 0;
  settings.pose.iterations_per_round = 100;
  settings.chi2_line = 1e9;  // keep every observation: the comparison is of the minimum
  settings.pose.chi2_mono = 1e9;
  settings.pose.chi2_stereo = 1e9;
  const PointLinePoseResult result = optimize_pose_points_lines(initial, camera, test::kSyntheticBf,
                                                                points, lines, weights, settings);
  const double apart =
      (result.T_camera_world.inverse().translation() - reference.inverse().translation()).norm();
  const double angle = (result.T_camera_world.inverse() * reference).rotation_angle();
  const double moved = (initial.inverse().translation() - reference.inverse().translation()).norm();
  std::cout << "[ point-line pose ] hand-written vs Ceres minimum: " << apart << " m, " << angle
            << " rad apart (the start was " << moved << " m off)\n";
  EXPECT_GT(moved, 0.01);
  EXPECT_LT(apart, 1e-7);
  EXPECT_LT(angle, 1e-8);
  EXPECT_EQ(result.point_inliers, 30);
  EXPECT_EQ(result.line_inliers, 20);
}

// The whole scheme (Huber kernels, 4 rounds, outliers re-classified after each) against the same
// scheme on Ceres run to convergence, on a frame with gross outliers of both kinds: the same
// classification and the same pose. Ceres with its default tolerances (what the tracker ran
// before) stops short of that pose; the distance is printed for comparison.
TEST(PointLinePose, HandWrittenSchemeMatchesTheConvergedCeresScheme) {
  const PinholeCamera camera = test::synthetic_camera();
  std::mt19937 rng(35);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const SE3 truth = test::synthetic_keyframe_pose(2, 0.2);
  std::vector<PoseObservation> points;
  while (points.size() < 200) {
    const Eigen::Vector3d point = truth.inverse() * test::synthetic_point(rng, -1.5, 1.5);
    auto measurement = test::observe(camera, test::kSyntheticBf, truth, point, unit(rng) < 0.6,
                                     static_cast<int>(points.size() % 4), rng);
    if (!measurement) {
      continue;
    }
    if (unit(rng) < 0.1) {
      test::make_gross_outlier(*measurement, 15.0 + 15.0 * unit(rng), rng);
    }
    points.push_back({point, *measurement, false});
  }
  std::vector<LineObservation> lines;
  while (lines.size() < 60) {
    auto observation = observe_line(camera, truth, random_segment(rng), 0.7, rng);
    if (!observation) {
      continue;
    }
    if (unit(rng) < 0.15) {
      move_sideways(*observation, 20.0 + 20.0 * unit(rng));
    }
    lines.push_back(*observation);
  }
  const SE3 initial = test::perturb(truth, 0.03, 0.02, rng);
  const PointLineWeights weights{1.0, 0.4};

  std::vector<PoseObservation> reference_points = points;
  std::vector<LineObservation> reference_lines = lines;
  const SE3 reference =
      test::ceres_point_line_scheme(initial, camera, test::kSyntheticBf, reference_points,
                                    reference_lines, weights, test::converged_ceres_scheme());
  std::vector<PoseObservation> default_points = points;
  std::vector<LineObservation> default_lines = lines;
  const SE3 ceres_default = test::ceres_point_line_scheme(initial, camera, test::kSyntheticBf,
                                                          default_points, default_lines, weights);
  const PointLinePoseResult result =
      optimize_pose_points_lines(initial, camera, test::kSyntheticBf, points, lines, weights);

  const auto apart = [](const SE3& a, const SE3& b) {
    return (a.inverse().translation() - b.inverse().translation()).norm();
  };
  std::cout << "[ point-line pose ] hand-written vs converged Ceres scheme: "
            << apart(result.T_camera_world, reference)
            << " m; Ceres with default tolerances vs converged: " << apart(ceres_default, reference)
            << " m\n";
  EXPECT_LT(apart(result.T_camera_world, reference), 1e-7);
  EXPECT_LT((result.T_camera_world.inverse() * reference).rotation_angle(), 1e-7);
  int outliers = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(points[i].is_outlier, reference_points[i].is_outlier) << "point " << i;
    outliers += points[i].is_outlier ? 1 : 0;
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i].is_outlier, reference_lines[i].is_outlier) << "line " << i;
    outliers += lines[i].is_outlier ? 1 : 0;
  }
  EXPECT_GE(outliers, 20);  // the gross ones: the classification was put to the test
}

TEST(PointLineWeighting, FollowsEquations11And12) {
  PointLineWeightSettings settings;
  settings.rule = LineWeightRule::paper;
  settings.mu = 1.0;
  settings.ratio_limit = 0.5;
  PointLineWeighting weighting(settings);
  EXPECT_DOUBLE_EQ(weighting.weights().point, 1.0);  // nothing seen yet: points only
  EXPECT_DOUBLE_EQ(weighting.weights().line, 0.0);
  // N_p = 200, N_l = 40: r_r = 0.2, beta = 1 (to double precision), s_r = 0.3: M_p = 0.5.
  PointLineWeights w = weighting.add({200, 40, 0.3});
  EXPECT_NEAR(w.point, 0.5, 1e-12);
  EXPECT_NEAR(w.line, 0.5, 1e-12);
  // Second image: r_r = 0.4, s_r = 0.1, M_p = 0.5; means r = 0.3, M = 0.5.
  w = weighting.add({100, 40, 0.1});
  EXPECT_NEAR(w.point, 0.5, 1e-12);
  // Third: N_p = 2, N_l = 6: r_r = 3, beta = 1 / (e^-2 + 1); mean r = 3.6 / 3 = 1.2 > 0.5,
  // so lambda_p = 1.25 * 1.2 = 1.5 and lambda_l = |1 - 1.5| = 0.5.
  w = weighting.add({2, 6, 0.0});
  EXPECT_NEAR(w.point, 1.5, 1e-12);
  EXPECT_NEAR(w.line, 0.5, 1e-12);
  EXPECT_EQ(weighting.images(), 3U);
}

TEST(PointLineWeighting, AnchoredRuleKeepsPointsAtOneAndCapsLines) {
  PointLineWeighting weighting;  // the default rule: anchored
  // M_p = 0.5 as in the first image above: lambda_l = 0.5, points stay at 1.
  PointLineWeights w = weighting.add({200, 40, 0.3});
  EXPECT_DOUBLE_EQ(w.point, 1.0);
  EXPECT_NEAR(w.line, 0.5, 1e-12);
  // Few points, many lines (r_r = 3): the mean score passes 1 and the line weight stops there.
  w = weighting.add({2, 6, 0.0});
  EXPECT_DOUBLE_EQ(w.point, 1.0);
  EXPECT_DOUBLE_EQ(w.line, 1.0);
}

}  // namespace
}  // namespace stillslam
