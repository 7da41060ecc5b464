#pragma once
// The point-line pose solve as the tracker ran it on Ceres before the hand-written LM took over
// (optimize/point_line_pose_solver): one Ceres problem per round (points constant, lines through
// LineReprojectionCost), eq 10's Huber on both kinds, each round continuing from the last one's
// pose, every observation re-classified by its chi-square after each round. The reference the
// hand-written solve is tested (tests/optimize) and timed (bench/optimize_bench) against; with
// tight tolerances it is the scheme's exact answer, with Ceres's default ones (a 1e-6 relative
// function tolerance) what the tracker used to get.
#include <cmath>
#include <span>
#include <vector>

#include <ceres/ceres.h>

#include "stillslam/optimize/line_reprojection_cost.hpp"
#include "stillslam/optimize/point_line_pose_solver.hpp"
#include "stillslam/optimize/reprojection_cost.hpp"
#include "stillslam/optimize/se3_manifold.hpp"

namespace stillslam::test {

struct CeresSchemeSettings {
  int rounds = 4;
  int iterations_per_round = 10;
  // Ceres's defaults; the converged reference sets all three near zero.
  double function_tolerance = 1e-6;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
  double line_huber_delta_px = 2.0;
};

// Rewrites the observations' is_outlier flags as the tracker's solve does; returns the pose.
inline SE3 ceres_point_line_scheme(const SE3& initial, const PinholeCamera& camera, double bf,
                                   std::span<PoseObservation> points,
                                   std::span<LineObservation> lines,
                                   const PointLineWeights& weights,
                                   const CeresSchemeSettings& settings = {}) {
  const ProjectionIntrinsics intrinsics(camera, bf);
  Se3Parameters pose = to_parameters(initial);
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(points.size());
  for (const PoseObservation& observation : points) {
    positions.push_back(observation.point_world);
  }
  for (int round = 0; round < settings.rounds; ++round) {
    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    Se3Manifold manifold;
    problem.AddParameterBlock(pose.data(), kSe3AmbientSize, &manifold);
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (points[i].is_outlier) {
        continue;
      }
      KeypointMeasurement measurement = points[i].measurement;
      measurement.weight *= weights.point;
      const double threshold = chi2_threshold(measurement, kChi2Mono95, kChi2Stereo95);
      problem.AddResidualBlock(make_reprojection_cost(intrinsics, measurement).release(),
                               make_reprojection_loss(measurement, threshold).release(),
                               pose.data(), positions[i].data());
      problem.SetParameterBlockConstant(positions[i].data());
    }
    for (const LineObservation& observation : lines) {
      if (observation.is_outlier) {
        continue;
      }
      LineMeasurement measurement = observation.measurement;
      measurement.weight *= weights.line;
      problem.AddResidualBlock(
          new LineReprojectionCost(camera, observation.line_world, measurement),
          make_line_loss(measurement, settings.line_huber_delta_px).release(), pose.data());
    }
    if (problem.NumResidualBlocks() > 0) {
      ceres::Solver::Options options;
      options.linear_solver_type = ceres::DENSE_QR;
      options.max_num_iterations = settings.iterations_per_round;
      options.function_tolerance = settings.function_tolerance;
      options.gradient_tolerance = settings.gradient_tolerance;
      options.parameter_tolerance = settings.parameter_tolerance;
      options.num_threads = 1;
      options.logging_type = ceres::SILENT;
      ceres::Solver::Summary summary;
      ceres::Solve(options, &problem, &summary);
    }
    const SE3 T_camera_world = se3_from_parameters(pose.data());
    for (PoseObservation& observation : points) {
      const auto chi2 = reprojection_chi2(intrinsics, T_camera_world * observation.point_world,
                                          observation.measurement);
      observation.is_outlier =
          !chi2 || *chi2 > chi2_threshold(observation.measurement, kChi2Mono95, kChi2Stereo95);
    }
    for (LineObservation& observation : lines) {
      const double chi2 =
          line_chi2(camera, T_camera_world, observation.line_world, observation.measurement);
      observation.is_outlier = !std::isfinite(chi2) || chi2 > kChi2Mono95;
    }
  }
  return se3_from_parameters(pose.data());
}

// The scheme run to convergence: the exact answer of its rounds.
inline CeresSchemeSettings converged_ceres_scheme() {
  CeresSchemeSettings settings;
  settings.iterations_per_round = 200;
  settings.function_tolerance = 1e-15;
  settings.gradient_tolerance = 1e-15;
  settings.parameter_tolerance = 1e-15;
  return settings;
}

}  // namespace stillslam::test
