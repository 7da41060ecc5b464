#include "stillslam/optimize/point_line_pose_solver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include <ceres/ceres.h>

#include "stillslam/optimize/reprojection_cost.hpp"

namespace stillslam {
namespace {

int count_inliers(auto observations) {
  return static_cast<int>(std::count_if(observations.begin(), observations.end(),
                                        [](const auto& o) { return !o.is_outlier; }));
}

// One Levenberg-Marquardt solve over the observations not flagged outliers.
SE3 solve_round(const SE3& initial, const PinholeCamera& camera, double bf,
                std::span<const PoseObservation> points, std::span<const LineObservation> lines,
                const PointLineWeights& weights, const PointLinePoseSettings& settings) {
  Se3Parameters pose = to_parameters(initial);
  ceres::Problem::Options options;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(options);
  Se3Manifold manifold;
  problem.AddParameterBlock(pose.data(), kSe3AmbientSize, &manifold);
  const ProjectionIntrinsics intrinsics(camera, bf);
  std::vector<std::array<double, 3>> point_blocks;
  point_blocks.reserve(points.size());
  for (const PoseObservation& observation : points) {
    if (observation.is_outlier) {
      continue;
    }
    KeypointMeasurement measurement = observation.measurement;
    measurement.weight *= weights.point;
    const Eigen::Vector3d& p = observation.point_world;
    point_blocks.push_back({p.x(), p.y(), p.z()});
    const double threshold = chi2_threshold(measurement, settings.chi2_mono, settings.chi2_stereo);
    problem.AddResidualBlock(make_reprojection_cost(intrinsics, measurement).release(),
                             make_reprojection_loss(measurement, threshold).release(), pose.data(),
                             point_blocks.back().data());
    problem.SetParameterBlockConstant(point_blocks.back().data());
  }
  for (const LineObservation& observation : lines) {
    if (observation.is_outlier) {
      continue;
    }
    LineMeasurement measurement = observation.measurement;
    measurement.weight *= weights.line;
    problem.AddResidualBlock(new LineReprojectionCost(camera, observation.line_world, measurement),
                             make_line_loss(measurement, settings.line_huber_delta_px).release(),
                             pose.data());
  }
  if (problem.NumResidualBlocks() == 0) {
    return initial;
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = settings.iterations_per_round;
  solver_options.logging_type = ceres::SILENT;
  solver_options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  return se3_from_parameters(pose.data());
}

}  // namespace

double line_chi2(const PinholeCamera& camera, const SE3& T_camera_world,
                 const LineObservation& observation) {
  return line_chi2(camera, T_camera_world, observation.line_world, observation.measurement);
}

PointLinePoseResult optimize_pose_points_lines(const SE3& initial_T_camera_world,
                                               const PinholeCamera& camera, double bf,
                                               std::span<PoseObservation> points,
                                               std::span<LineObservation> lines,
                                               const PointLineWeights& weights,
                                               const PointLinePoseSettings& settings) {
  PointLinePoseResult result;
  result.T_camera_world = initial_T_camera_world;
  if (static_cast<int>(points.size() + lines.size()) >= settings.min_observations) {
    const ProjectionIntrinsics intrinsics(camera, bf);
    for (int round = 0; round < settings.rounds; ++round) {
      result.T_camera_world =
          solve_round(result.T_camera_world, camera, bf, points, lines, weights, settings);
      ++result.rounds_run;
      const Eigen::Matrix3d rotation = result.T_camera_world.rotation_matrix();
      for (PoseObservation& observation : points) {
        const Eigen::Vector3d point_camera =
            rotation * observation.point_world + result.T_camera_world.translation();
        const std::optional<double> chi2 =
            reprojection_chi2(intrinsics, point_camera, observation.measurement);
        observation.is_outlier =
            !chi2 || *chi2 > chi2_threshold(observation.measurement, settings.chi2_mono,
                                            settings.chi2_stereo);
      }
      for (LineObservation& observation : lines) {
        const double chi2 = line_chi2(camera, result.T_camera_world, observation);
        observation.is_outlier = !std::isfinite(chi2) || chi2 > settings.chi2_line;
      }
    }
  }
  result.point_inliers = count_inliers(points);
  result.line_inliers = count_inliers(lines);
  return result;
}

}  // namespace stillslam
