#include "stillslam/optimize/point_line_pose_solver.hpp"

#include <algorithm>

namespace stillslam {
namespace {

int count_inliers(auto observations) {
  return static_cast<int>(std::count_if(observations.begin(), observations.end(),
                                        [](const auto& o) { return !o.is_outlier; }));
}

}  // namespace

PointLinePoseResult optimize_pose_points_lines(const SE3& initial_T_camera_world,
                                               const PinholeCamera& camera, double bf,
                                               std::span<PoseObservation> points,
                                               std::span<LineObservation> lines,
                                               const PointLineWeights& weights,
                                               const PointLinePoseSettings& settings) {
  PoseLineTerms terms;
  terms.lines = lines;
  terms.point_weight = weights.point;
  terms.line_weight = weights.line;
  terms.huber_delta_px = settings.line_huber_delta_px;
  terms.chi2_line = settings.chi2_line;
  const PoseOptimizationResult solved =
      optimize_pose(initial_T_camera_world, camera, bf, points, settings.pose, terms);
  PointLinePoseResult result;
  result.T_camera_world = solved.T_camera_world;
  result.rounds_run = solved.rounds_run;
  result.point_inliers = count_inliers(points);
  result.line_inliers = count_inliers(lines);
  return result;
}

}  // namespace stillslam
