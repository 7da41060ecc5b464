// Point-line pose optimisation (YPL-SLAM eqs 8-12): the line residual's analytic Jacobian
// against finite differences on the SE(3) manifold, a pose solved from lines alone, and the
// weights of eqs 11-12 against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "optimize/synthetic_scene.hpp"
#include "stillslam/optimize/point_line_pose_solver.hpp"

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
    if (is_gross) {  // a wrong match: the segment moved 20-40 px sideways
      const Eigen::Vector2d direction =
          (observation->measurement.end - observation->measurement.start).normalized();
      const Eigen::Vector2d normal(-direction.y(), direction.x());
      const double shift = 20.0 + 20.0 * unit(rng);
      observation->measurement.start += shift * normal;
      observation->measurement.end += shift * normal;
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
  std::vector<LineObservation> lines;
  while (lines.size() < 15) {
    if (auto observation = observe_line(camera, truth, random_segment(rng), 1.0, rng)) {
      lines.push_back(*observation);
    }
  }
  const SE3 initial = test::perturb(truth, 0.03, 0.02, rng);
  const PointLinePoseResult result =
      optimize_pose_points_lines(initial, camera, test::kSyntheticBf, points, lines, {0.5, 0.5});
  const double translation_error =
      (result.T_camera_world.inverse().translation() - truth.inverse().translation()).norm();
  EXPECT_LT(translation_error, 0.01);
  EXPECT_GE(result.point_inliers, 12);
  EXPECT_GE(result.line_inliers, 12);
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
