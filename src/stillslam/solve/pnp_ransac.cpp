#include "stillslam/solve/pnp_ransac.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace stillslam::solve {
namespace {

constexpr std::size_t kPnpSample = 4;  // three for P3P, one to choose among its roots

// Second over first singular value of the centred points: ~0 when they lie on a line or coincide.
double spread_ratio(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 3) {
    return 0.0;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) {
    mean += p;
  }
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    scatter += (p - mean) * (p - mean).transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(scatter);
  const Eigen::Vector3d s = svd.singularValues();  // variances: square roots give lengths
  return s(0) > 0.0 ? std::sqrt(s(1) / s(0)) : 0.0;
}

std::optional<SE3> solve_minimal(std::span<const PnpCorrespondence> correspondences,
                                 const std::vector<std::size_t>& sample, const cv::Mat& K) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const std::size_t i : sample) {
    const auto& c = correspondences[i];
    object.emplace_back(c.point_world.x(), c.point_world.y(), c.point_world.z());
    image.emplace_back(c.pixel.x(), c.pixel.y());
  }
  cv::Mat rvec;
  cv::Mat tvec;
  bool solved = false;
  try {
    solved = cv::solvePnP(object, image, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_AP3P);
  } catch (const cv::Exception&) {
    solved = false;  // OpenCV asserts on some degenerate configurations: just no hypothesis
  }
  if (!solved || rvec.empty() || tvec.empty()) {
    return std::nullopt;
  }
  cv::Mat rotation_cv;
  cv::Rodrigues(rvec, rotation_cv);
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  cv::cv2eigen(rotation_cv, rotation);
  cv::cv2eigen(tvec, translation);
  if (!rotation.allFinite() || !translation.allFinite()) {
    return std::nullopt;
  }
  return SE3(rotation, translation);
}

struct Gate {
  int inlier_count = 0;
  double squared_error_sum = 0.0;
};

Gate gate_inliers(std::span<const PnpCorrespondence> correspondences, const PinholeCamera& camera,
                  const SE3& T_camera_world, double chi2, std::vector<bool>& inliers) {
  Gate gate;
  for (std::size_t i = 0; i < correspondences.size(); ++i) {
    const auto& c = correspondences[i];
    const Eigen::Vector3d p = T_camera_world * c.point_world;
    bool inlier = false;
    if (p.z() > 0.0) {
      const double squared_error = (camera.project(p) - c.pixel).squaredNorm();
      inlier = squared_error < chi2 * c.sigma2;
      if (inlier) {
        gate.squared_error_sum += squared_error;
      }
    }
    inliers[i] = inlier;
    gate.inlier_count += inlier ? 1 : 0;
  }
  return gate;
}

std::vector<Eigen::Vector3d> selected_points(std::span<const PnpCorrespondence> correspondences,
                                             const std::vector<bool>& use) {
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < correspondences.size(); ++i) {
    if (use[i]) {
      points.push_back(correspondences[i].point_world);
    }
  }
  return points;
}

}  // namespace

std::optional<SE3> refine_pose_gauss_newton(std::span<const PnpCorrespondence> correspondences,
                                            const std::vector<bool>& use,
                                            const PinholeCamera& camera, const SE3& initial,
                                            int iterations) {
  SE3 pose = initial;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    Matrix6d H = Matrix6d::Zero();
    Vector6d b = Vector6d::Zero();
    for (std::size_t i = 0; i < correspondences.size(); ++i) {
      if (!use[i]) {
        continue;
      }
      const auto& c = correspondences[i];
      const Eigen::Vector3d p = pose * c.point_world;
      if (!(p.z() > 0.0)) {
        continue;
      }
      const double inverse_z = 1.0 / p.z();
      const Eigen::Vector2d residual = camera.project(p) - c.pixel;
      // d project / d p, then d p / d xi for the left update T <- exp(xi) T with xi = [rho; phi]:
      // p + rho + phi x p, i.e. [I, -[p]x].
      Eigen::Matrix<double, 2, 3> d_projection;
      d_projection << camera.fx() * inverse_z, 0.0, -camera.fx() * p.x() * inverse_z * inverse_z,
          0.0, camera.fy() * inverse_z, -camera.fy() * p.y() * inverse_z * inverse_z;
      Eigen::Matrix<double, 3, 6> d_point;
      d_point.leftCols<3>().setIdentity();
      d_point.rightCols<3>() = -hat(p);
      const Eigen::Matrix<double, 2, 6> J = d_projection * d_point;
      const double weight = 1.0 / c.sigma2;
      H += weight * J.transpose() * J;
      b -= weight * J.transpose() * residual;
    }
    const Eigen::LDLT<Matrix6d> ldlt(H);
    if (ldlt.info() != Eigen::Success ||
        !(ldlt.vectorD().minCoeff() > 1e-12 * H.diagonal().maxCoeff())) {
      return std::nullopt;  // too few points or a configuration that fixes no pose
    }
    const Vector6d step = ldlt.solve(b);
    if (!step.allFinite()) {
      return std::nullopt;
    }
    pose = SE3::exp(step) * pose;
    if (step.norm() < 1e-14) {
      break;
    }
  }
  return pose;
}

PnpResult estimate_pose_pnp_ransac(std::span<const PnpCorrespondence> correspondences,
                                   const PinholeCamera& camera, const PnpSettings& settings) {
  PnpResult result;
  const std::size_t n = correspondences.size();
  result.inliers.assign(n, false);
  const auto min_inliers =
      static_cast<std::size_t>(std::max(settings.ransac.min_inliers, static_cast<int>(kPnpSample)));
  if (n < min_inliers) {
    return result;
  }

  const cv::Mat K = camera.intrinsic_matrix();
  std::mt19937 rng(settings.ransac.seed);
  std::vector<std::size_t> sample;
  std::vector<Eigen::Vector3d> sample_points(kPnpSample);
  std::vector<bool> inliers(n, false);

  std::optional<SE3> best_pose;
  Gate best;
  int needed = settings.ransac.max_iterations;
  int iteration = 0;
  while (iteration < needed) {
    ++iteration;
    draw_distinct_indices(rng, n, kPnpSample, sample);
    for (std::size_t j = 0; j < kPnpSample; ++j) {
      sample_points[j] = correspondences[sample[j]].point_world;
    }
    if (!(spread_ratio(sample_points) > settings.min_spread_ratio)) {
      continue;  // collinear sample: P3P has a continuum of solutions
    }
    const auto pose = solve_minimal(correspondences, sample, K);
    if (!pose) {
      continue;
    }
    const Gate gate = gate_inliers(correspondences, camera, *pose, settings.inlier_chi2, inliers);
    if (gate.inlier_count > best.inlier_count ||
        (gate.inlier_count == best.inlier_count && best_pose &&
         gate.squared_error_sum < best.squared_error_sum)) {
      best_pose = pose;
      best = gate;
      needed = required_ransac_iterations(
          static_cast<double>(best.inlier_count) / static_cast<double>(n),
          static_cast<int>(kPnpSample), settings.ransac.probability,
          settings.ransac.max_iterations);
    }
  }
  result.iterations = iteration;
  if (!best_pose || best.inlier_count < static_cast<int>(min_inliers)) {
    return result;
  }

  // Refine on the consensus set and re-gate, as ORB-SLAM's PnPsolver::Refine does.
  SE3 pose = *best_pose;
  Gate gate = gate_inliers(correspondences, camera, pose, settings.inlier_chi2, inliers);
  for (int round = 0; round < settings.refinement_rounds; ++round) {
    const auto refined = refine_pose_gauss_newton(correspondences, inliers, camera, pose,
                                                  settings.gauss_newton_iterations);
    if (!refined) {
      return result;
    }
    std::vector<bool> refined_inliers(n, false);
    const Gate refined_gate =
        gate_inliers(correspondences, camera, *refined, settings.inlier_chi2, refined_inliers);
    if (refined_gate.inlier_count < static_cast<int>(min_inliers)) {
      break;  // keep the previous round's pose
    }
    pose = *refined;
    gate = refined_gate;
    inliers = std::move(refined_inliers);
  }
  if (gate.inlier_count < static_cast<int>(min_inliers) ||
      !(spread_ratio(selected_points(correspondences, inliers)) > settings.min_spread_ratio)) {
    return result;
  }

  result.T_camera_world = pose;
  result.inliers = std::move(inliers);
  result.inlier_count = gate.inlier_count;
  result.rms_reprojection_px = std::sqrt(gate.squared_error_sum / gate.inlier_count);
  result.valid = true;
  return result;
}

}  // namespace stillslam::solve
