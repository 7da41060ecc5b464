#include "stillslam/optimize/pose_optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "stillslam/optimize/line_reprojection_cost.hpp"

namespace stillslam {
namespace {

// Huber kernel on the chi-square s (g2o's RobustKernelHuber with delta^2 = threshold):
// rho(s) = s for s <= delta^2, 2 delta sqrt(s) - delta^2 beyond; rho'(s) weighs the normal
// equations (iteratively reweighted least squares).
struct RobustCost {
  double rho = 0.0;
  double weight = 1.0;  // rho'(s)
};

RobustCost huber(double chi2, double delta2, bool robust) {
  if (!robust || chi2 <= delta2) {
    return {chi2, 1.0};
  }
  const double root = std::sqrt(chi2);
  const double delta = std::sqrt(delta2);
  return {2.0 * delta * root - delta2, delta / root};
}

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// Normal equations H delta = -g of the robustified cost at one pose.
struct NormalEquations {
  Matrix6 hessian = Matrix6::Zero();
  Vector6 gradient = Vector6::Zero();
  double cost = 0.0;
};

class PoseProblem {
 public:
  PoseProblem(const ProjectionIntrinsics& intrinsics, const Eigen::Matrix3d& k_line,
              std::span<const PoseObservation> observations, const PoseLineTerms& lines,
              const PoseOptimizerSettings& settings)
      : intrinsics_(intrinsics),
        k_line_(k_line),
        observations_(observations),
        lines_(lines),
        settings_(settings) {}

  void set_robust(bool robust) { robust_ = robust; }

  // Cost (and, with linearise, the normal equations) over the observations not flagged outliers.
  NormalEquations evaluate(const SE3& T_camera_world, bool linearise) const {
    NormalEquations equations;
    const Eigen::Matrix3d rotation = T_camera_world.rotation_matrix();
    const Eigen::Vector3d& translation = T_camera_world.translation();
    for (const PoseObservation& observation : observations_) {
      if (observation.is_outlier) {
        continue;
      }
      const Eigen::Vector3d point_camera = rotation * observation.point_world + translation;
      if (point_camera.z() <= kMinPositiveDepth) {
        continue;  // classified as an outlier at the end of the round
      }
      if (observation.measurement.is_stereo()) {
        accumulate<3>(point_camera, observation.measurement, linearise, equations);
      } else {
        accumulate<2>(point_camera, observation.measurement, linearise, equations);
      }
    }
    for (const LineObservation& observation : lines_.lines) {
      if (!observation.is_outlier) {
        accumulate_line(observation.line_world.transformed(T_camera_world), observation.measurement,
                        linearise, equations);
      }
    }
    return equations;
  }

 private:
  template <int kDim>
  void accumulate(const Eigen::Vector3d& point_camera, const KeypointMeasurement& measurement,
                  bool linearise, NormalEquations& equations) const {
    const ErrorVector<kDim> error =
        project_point<kDim>(intrinsics_, point_camera) - measured_vector<kDim>(measurement);
    const double chi2 = measurement.inv_sigma2 * error.squaredNorm();
    const double delta2 = kDim == 3 ? settings_.chi2_stereo : settings_.chi2_mono;
    const RobustCost robust = huber(chi2, delta2, robust_);
    // lambda_p is 1 without lines: the product leaves ORB-SLAM2's weights exactly as they are.
    const double weight = measurement.weight * lines_.point_weight;
    equations.cost += weight * robust.rho;
    if (!linearise) {
      return;
    }
    const Eigen::Matrix<double, kDim, 6> jacobian =
        projection_jacobian<kDim>(intrinsics_, point_camera) *
        camera_point_pose_jacobian(point_camera);
    const double information = weight * measurement.inv_sigma2 * robust.weight;
    equations.hessian.noalias() += information * jacobian.transpose() * jacobian;
    equations.gradient.noalias() += information * jacobian.transpose() * error;
  }

  // Eq 8: the endpoints' distances to the projected line; eq 10's Huber on their norm.
  void accumulate_line(const PluckerLine& line_camera, const LineMeasurement& measurement,
                       bool linearise, NormalEquations& equations) const {
    const LineErrorWithJacobian error = line_error(k_line_, line_camera.moment(), measurement);
    if (!error.error.allFinite()) {
      return;  // the line passes through the camera centre: no image line, no pull
    }
    const double weight = measurement.weight * lines_.line_weight;
    const double chi2 = measurement.inv_sigma2 * error.error.squaredNorm();
    const double delta2 = measurement.inv_sigma2 * lines_.huber_delta_px * lines_.huber_delta_px;
    const RobustCost robust = huber(chi2, delta2, robust_);
    equations.cost += weight * robust.rho;
    if (!linearise) {
      return;
    }
    const Eigen::Matrix<double, 2, 6> jacobian =
        error.d_error_d_moment * line_moment_pose_jacobian(line_camera);
    const double information = weight * measurement.inv_sigma2 * robust.weight;
    equations.hessian.noalias() += information * jacobian.transpose() * jacobian;
    equations.gradient.noalias() += information * jacobian.transpose() * error.error;
  }

  ProjectionIntrinsics intrinsics_;
  Eigen::Matrix3d k_line_;
  std::span<const PoseObservation> observations_;
  const PoseLineTerms& lines_;
  const PoseOptimizerSettings& settings_;
  bool robust_ = true;
};

// Levenberg-Marquardt with Nielsen's damping update (as g2o's OptimizationAlgorithmLevenberg).
SE3 levenberg_marquardt(const PoseProblem& problem, SE3 pose, int iterations) {
  constexpr double kInitialDampingFactor = 1e-5;  // tau: lambda_0 = tau * max diag(H) (g2o)
  constexpr int kMaxRejectedSteps = 10;
  // A step this small (metres / radians) changes nothing that matters: the round has converged.
  constexpr double kConvergedStepNorm = 1e-9;
  double lambda = -1.0;
  double nu = 2.0;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    const NormalEquations equations = problem.evaluate(pose, true);
    if (lambda < 0.0) {
      lambda = kInitialDampingFactor * equations.hessian.diagonal().maxCoeff();
    }
    bool accepted = false;
    for (int attempt = 0; attempt < kMaxRejectedSteps && !accepted; ++attempt) {
      Matrix6 damped = equations.hessian;
      damped.diagonal().array() += lambda;
      const Vector6 step = damped.ldlt().solve(-equations.gradient);
      if (!step.allFinite()) {
        return pose;
      }
      const SE3 candidate = SE3::exp(step) * pose;
      const double candidate_cost = problem.evaluate(candidate, false).cost;
      // Gain ratio: actual over predicted decrease of the (1/2-less) quadratic model.
      const double predicted = step.dot(lambda * step - equations.gradient);
      const double gain = (equations.cost - candidate_cost) / std::max(predicted, 1e-300);
      if (candidate_cost < equations.cost) {
        pose = candidate;
        const double shrink = 1.0 - std::pow(2.0 * gain - 1.0, 3);
        lambda *= std::max(1.0 / 3.0, shrink);
        nu = 2.0;
        accepted = true;
        if (step.norm() < kConvergedStepNorm) {
          return pose;
        }
      } else {
        lambda *= nu;
        nu *= 2.0;
      }
    }
    if (!accepted) {
      return pose;  // no step decreases the cost: converged to numerical precision
    }
  }
  return pose;
}

}  // namespace

PoseOptimizationResult optimize_pose(const SE3& initial_T_camera_world, const PinholeCamera& camera,
                                     double bf, std::span<PoseObservation> observations,
                                     const PoseOptimizerSettings& settings,
                                     const PoseLineTerms& lines) {
  PoseOptimizationResult result;
  result.T_camera_world = initial_T_camera_world;
  const auto inliers = [](auto& kind) {
    return static_cast<int>(
        std::count_if(kind.begin(), kind.end(), [](const auto& o) { return !o.is_outlier; }));
  };
  const auto count_inliers = [&] { return inliers(observations) + inliers(lines.lines); };
  if (static_cast<int>(observations.size() + lines.lines.size()) < settings.min_observations) {
    result.inlier_count = count_inliers();
    return result;
  }
  const ProjectionIntrinsics intrinsics(camera, bf);
  PoseProblem problem(intrinsics, line_projection_matrix(camera), observations, lines, settings);
  SE3 pose = initial_T_camera_world;
  for (int round = 0; round < settings.rounds; ++round) {
    if (settings.restart_each_round) {
      pose = initial_T_camera_world;
    }
    problem.set_robust(round < settings.robust_rounds);
    pose = levenberg_marquardt(problem, pose, settings.iterations_per_round);
    ++result.rounds_run;
    // Re-classify every observation, the excluded ones too, at the round's pose.
    const Eigen::Matrix3d rotation = pose.rotation_matrix();
    for (PoseObservation& observation : observations) {
      const Eigen::Vector3d point_camera = rotation * observation.point_world + pose.translation();
      const std::optional<double> chi2 =
          reprojection_chi2(intrinsics, point_camera, observation.measurement);
      observation.is_outlier =
          !chi2 ||
          *chi2 > chi2_threshold(observation.measurement, settings.chi2_mono, settings.chi2_stereo);
    }
    for (LineObservation& observation : lines.lines) {
      const double chi2 = line_chi2(camera, pose, observation.line_world, observation.measurement);
      observation.is_outlier = !std::isfinite(chi2) || chi2 > lines.chi2_line;
    }
    if (count_inliers() < settings.min_inliers) {
      break;
    }
  }
  result.T_camera_world = pose;
  result.inlier_count = count_inliers();
  return result;
}

}  // namespace stillslam
