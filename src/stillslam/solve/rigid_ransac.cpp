#include "stillslam/solve/rigid_ransac.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/SVD>

#include "stillslam/eval/alignment.hpp"

namespace stillslam::solve {
namespace {

constexpr std::size_t kRigidSample = 3;

double spread_ratio(const Eigen::Matrix3Xd& points) {
  if (points.cols() < 3) {
    return 0.0;
  }
  const Eigen::Matrix3Xd centred = points.colwise() - points.rowwise().mean();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(centred * centred.transpose());
  const Eigen::Vector3d s = svd.singularValues();
  return s(0) > 0.0 ? std::sqrt(s(1) / s(0)) : 0.0;
}

// Horn / Umeyama closed form via eval's align_positions (model = points in b, data = points in
// a, so the result maps b into a). The spread check first rules out the inputs it cannot solve.
std::optional<Sim3> closed_form(std::span<const PointPairObservation> pairs,
                                const std::vector<std::size_t>& subset,
                                const RigidSettings& settings) {
  Eigen::Matrix3Xd points_a(3, static_cast<Eigen::Index>(subset.size()));
  Eigen::Matrix3Xd points_b(3, static_cast<Eigen::Index>(subset.size()));
  for (std::size_t j = 0; j < subset.size(); ++j) {
    points_a.col(static_cast<Eigen::Index>(j)) = pairs[subset[j]].point_a;
    points_b.col(static_cast<Eigen::Index>(j)) = pairs[subset[j]].point_b;
  }
  if (!(spread_ratio(points_a) > settings.min_spread_ratio) ||
      !(spread_ratio(points_b) > settings.min_spread_ratio)) {
    return std::nullopt;
  }
  const Sim3 S = align_positions(points_b, points_a,
                                 settings.estimate_scale ? Alignment::sim3 : Alignment::se3);
  if (!(S.scale() > 0.0) || !std::isfinite(S.scale()) || !S.translation().allFinite()) {
    return std::nullopt;
  }
  return S;
}

bool projects_within(const PinholeCamera& camera, const Eigen::Vector3d& point_camera,
                     const Eigen::Vector2d& pixel, double gate) {
  return point_camera.z() > 0.0 && (camera.project(point_camera) - pixel).squaredNorm() < gate;
}

}  // namespace

int gate_inliers(std::span<const PointPairObservation> pairs, const PinholeCamera& camera_a,
                 const PinholeCamera& camera_b, const Sim3& S_a_b, double chi2,
                 std::vector<bool>& inliers) {
  const Sim3 S_b_a = S_a_b.inverse();
  int count = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& p = pairs[i];
    const bool inlier =
        projects_within(camera_a, S_a_b * p.point_b, p.pixel_a, chi2 * p.sigma2_a) &&
        projects_within(camera_b, S_b_a * p.point_a, p.pixel_b, chi2 * p.sigma2_b);
    inliers[i] = inlier;
    count += inlier ? 1 : 0;
  }
  return count;
}

namespace {

std::vector<std::size_t> indices_of(const std::vector<bool>& mask) {
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (mask[i]) {
      indices.push_back(i);
    }
  }
  return indices;
}

}  // namespace

RigidResult estimate_transform_ransac(std::span<const PointPairObservation> pairs,
                                      const PinholeCamera& camera_a, const PinholeCamera& camera_b,
                                      const RigidSettings& settings) {
  RigidResult result;
  const std::size_t n = pairs.size();
  result.inliers.assign(n, false);
  const int min_inliers = std::max(settings.ransac.min_inliers, static_cast<int>(kRigidSample));
  if (n < static_cast<std::size_t>(min_inliers)) {
    return result;
  }

  std::mt19937 rng(settings.ransac.seed);
  std::vector<std::size_t> sample;
  std::vector<bool> inliers(n, false);
  std::optional<Sim3> best;
  int best_count = 0;
  int needed = settings.ransac.max_iterations;
  int iteration = 0;
  while (iteration < needed) {
    ++iteration;
    draw_distinct_indices(rng, n, kRigidSample, sample);
    const auto S = closed_form(pairs, sample, settings);
    if (!S) {
      continue;
    }
    const int count = gate_inliers(pairs, camera_a, camera_b, *S, settings.inlier_chi2, inliers);
    if (count > best_count) {
      best = S;
      best_count = count;
      needed = required_ransac_iterations(
          static_cast<double>(count) / static_cast<double>(n), static_cast<int>(kRigidSample),
          settings.ransac.probability, settings.ransac.max_iterations);
    }
  }
  result.iterations = iteration;
  if (!best || best_count < min_inliers) {
    return result;
  }

  // Refit on every inlier: the least-squares closed form averages their noise. Keep it only when
  // it does not lose inliers (3D noise is not what the reprojection gate measures).
  gate_inliers(pairs, camera_a, camera_b, *best, settings.inlier_chi2, inliers);
  if (const auto refined = closed_form(pairs, indices_of(inliers), settings)) {
    std::vector<bool> refined_inliers(n, false);
    const int refined_count =
        gate_inliers(pairs, camera_a, camera_b, *refined, settings.inlier_chi2, refined_inliers);
    if (refined_count >= best_count) {
      best = refined;
      best_count = refined_count;
      inliers = std::move(refined_inliers);
    }
  }
  if (!closed_form(pairs, indices_of(inliers), settings)) {
    return result;  // the consensus set is collinear: the rotation about it is arbitrary
  }

  result.S_a_b = *best;
  result.inliers = std::move(inliers);
  result.inlier_count = best_count;
  result.valid = true;
  return result;
}

}  // namespace stillslam::solve
