#include "stillslam/optimize/bundle_adjuster.hpp"

#include <memory>
#include <string>

#include <ceres/ceres.h>

#include "stillslam/optimize/reprojection_cost.hpp"
#include "stillslam/optimize/se3_manifold.hpp"
#include "stillslam/optimize/stop_flag_callback.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

void validate(const BundleProblem& problem) {
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    const BundleObservation& observation = problem.observations[i];
    const std::string where = "bundle adjustment: observation " + std::to_string(i);
    if (observation.keyframe_index >= problem.keyframes.size()) {
      throw Error(where + " names keyframe index " + std::to_string(observation.keyframe_index) +
                  " but the problem has " + std::to_string(problem.keyframes.size()) +
                  " keyframes");
    }
    if (observation.point_index >= problem.points.size()) {
      throw Error(where + " names point index " + std::to_string(observation.point_index) +
                  " but the problem has " + std::to_string(problem.points.size()) + " points");
    }
    if (observation.measurement.is_stereo() && !(problem.bf > 0.0)) {
      throw Error(where + " is stereo-like (has u_right) but the problem's bf is " +
                  std::to_string(problem.bf) + "; Camera.bf must be positive");
    }
    if (!(observation.measurement.inv_sigma2 > 0.0) || !(observation.measurement.weight > 0.0)) {
      throw Error(where + " has a non-positive inv_sigma2 or weight");
    }
  }
}

struct PassOutcome {
  int iterations = 0;
  bool aborted = false;
  double initial_cost = 0.0;
  double final_cost = 0.0;
};

// Owns the parameter blocks across passes; each pass builds its own ceres::Problem over the
// observations still active (Ceres cannot change a residual's kernel, and rebuilding is cheap
// next to the solve).
class BundleSolver {
 public:
  BundleSolver(const BundleProblem& problem, const BundleAdjustmentOptions& options)
      : problem_(problem), options_(options), intrinsics_(problem.camera, problem.bf) {
    poses_.reserve(problem.keyframes.size());
    for (const BundleKeyframe& keyframe : problem.keyframes) {
      poses_.push_back(to_parameters(keyframe.T_camera_world));
    }
    points_.reserve(problem.points.size());
    for (const BundlePoint& point : problem.points) {
      points_.push_back(point.position_world);
    }
  }

  PassOutcome run_pass(const std::vector<bool>& active, bool robust, int iterations) {
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem ceres_problem(problem_options);
    std::vector<std::unique_ptr<ceres::CostFunction>> costs;
    std::vector<std::unique_ptr<ceres::LossFunction>> losses;
    std::vector<bool> keyframe_used(poses_.size(), false);
    std::vector<bool> point_used(points_.size(), false);
    for (std::size_t i = 0; i < problem_.observations.size(); ++i) {
      if (!active[i]) {
        continue;
      }
      const BundleObservation& observation = problem_.observations[i];
      costs.push_back(make_reprojection_cost(intrinsics_, observation.measurement));
      ceres::LossFunction* loss = nullptr;
      if (robust) {
        losses.push_back(make_reprojection_loss(
            observation.measurement,
            chi2_threshold(observation.measurement, options_.chi2_mono, options_.chi2_stereo)));
        loss = losses.back().get();
      }
      ceres_problem.AddResidualBlock(costs.back().get(), loss,
                                     poses_[observation.keyframe_index].data(),
                                     points_[observation.point_index].data());
      keyframe_used[observation.keyframe_index] = true;
      point_used[observation.point_index] = true;
    }
    if (costs.empty()) {
      return {};
    }
    int free_keyframes = 0;
    int free_points = 0;
    for (std::size_t k = 0; k < poses_.size(); ++k) {
      if (!keyframe_used[k]) {
        continue;
      }
      ceres_problem.SetManifold(poses_[k].data(), &manifold_);
      if (problem_.keyframes[k].fixed) {
        ceres_problem.SetParameterBlockConstant(poses_[k].data());
      } else {
        ++free_keyframes;
      }
    }
    for (std::size_t p = 0; p < points_.size(); ++p) {
      if (!point_used[p]) {
        continue;
      }
      if (problem_.points[p].fixed) {
        ceres_problem.SetParameterBlockConstant(points_[p].data());
      } else {
        ++free_points;
      }
    }
    if (free_keyframes == 0 && free_points == 0) {
      return {};
    }

    ceres::Solver::Options solver_options;
    configure_linear_solver(free_keyframes, free_points, keyframe_used, point_used, solver_options);
    solver_options.max_num_iterations = iterations;
    solver_options.num_threads = options_.num_threads;
    solver_options.logging_type = ceres::SILENT;
    solver_options.minimizer_progress_to_stdout = false;
    StopFlagCallback stop_callback(options_.stop_flag);
    solver_options.callbacks.push_back(&stop_callback);

    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &ceres_problem, &summary);
    PassOutcome outcome;
    // summary.iterations[0] is the evaluation at the start point, not a step.
    outcome.iterations =
        summary.iterations.empty() ? 0 : static_cast<int>(summary.iterations.size()) - 1;
    outcome.aborted = stop_callback.stopped();
    outcome.initial_cost = summary.initial_cost;
    outcome.final_cost = summary.final_cost;
    return outcome;
  }

  // True for the observations that pass the chi-square test with the point in front.
  [[nodiscard]] std::vector<bool> classify_inliers() const {
    std::vector<bool> inliers(problem_.observations.size(), false);
    for (std::size_t i = 0; i < problem_.observations.size(); ++i) {
      const BundleObservation& observation = problem_.observations[i];
      const Eigen::Vector3d point_camera =
          se3_from_parameters(poses_[observation.keyframe_index].data()) *
          points_[observation.point_index];
      const std::optional<double> chi2 =
          reprojection_chi2(intrinsics_, point_camera, observation.measurement);
      inliers[i] =
          chi2.has_value() && *chi2 <= chi2_threshold(observation.measurement, options_.chi2_mono,
                                                      options_.chi2_stereo);
    }
    return inliers;
  }

  void write_back(BundleProblem& problem) const {
    for (std::size_t k = 0; k < poses_.size(); ++k) {
      if (!problem.keyframes[k].fixed) {
        problem.keyframes[k].T_camera_world = se3_from_parameters(poses_[k].data());
      }
    }
    for (std::size_t p = 0; p < points_.size(); ++p) {
      if (!problem.points[p].fixed) {
        problem.points[p].position_world = points_[p];
      }
    }
  }

 private:
  void configure_linear_solver(int free_keyframes, int free_points,
                               const std::vector<bool>& keyframe_used,
                               const std::vector<bool>& point_used,
                               ceres::Solver::Options& solver_options) {
    if (free_keyframes == 0 || free_points == 0) {
      // Nothing to eliminate (or nothing left after elimination): a plain sparse solve.
      solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      return;
    }
    const bool dense = options_.linear_solver == BundleLinearSolver::dense_schur ||
                       (options_.linear_solver == BundleLinearSolver::automatic &&
                        free_keyframes <= options_.dense_schur_max_keyframes);
    solver_options.linear_solver_type = dense ? ceres::DENSE_SCHUR : ceres::SPARSE_SCHUR;
    // Points first (eliminated), then poses: the reduced camera system is 6 x keyframes.
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (std::size_t p = 0; p < points_.size(); ++p) {
      if (point_used[p]) {
        ordering->AddElementToGroup(points_[p].data(), 0);
      }
    }
    for (std::size_t k = 0; k < poses_.size(); ++k) {
      if (keyframe_used[k]) {
        ordering->AddElementToGroup(poses_[k].data(), 1);
      }
    }
    solver_options.linear_solver_ordering = ordering;
  }

  const BundleProblem& problem_;
  const BundleAdjustmentOptions& options_;
  ProjectionIntrinsics intrinsics_;
  Se3Manifold manifold_;
  std::vector<Se3Parameters> poses_;
  std::vector<Eigen::Vector3d> points_;
};

bool stop_requested(const BundleAdjustmentOptions& options) {
  return options.stop_flag != nullptr && options.stop_flag->load(std::memory_order_relaxed);
}

}  // namespace

BundleAdjustmentResult bundle_adjust(BundleProblem& problem,
                                     const BundleAdjustmentOptions& options) {
  validate(problem);
  BundleSolver solver(problem, options);
  BundleAdjustmentResult result;

  const std::vector<bool> all(problem.observations.size(), true);
  const PassOutcome first = solver.run_pass(all, true, options.first_pass_iterations);
  result.iterations = first.iterations;
  result.aborted = first.aborted || stop_requested(options);
  result.initial_cost = first.initial_cost;
  result.final_cost = first.final_cost;

  if (!result.aborted && options.second_pass) {
    const PassOutcome second = solver.run_pass(
        solver.classify_inliers(), options.robust_second_pass, options.second_pass_iterations);
    result.iterations += second.iterations;
    result.aborted = second.aborted;
    result.final_cost = second.final_cost;
  }

  const std::vector<bool> inliers = solver.classify_inliers();
  for (std::size_t i = 0; i < inliers.size(); ++i) {
    if (!inliers[i]) {
      result.outlier_observations.push_back(i);
    }
  }
  solver.write_back(problem);
  return result;
}

BundleAdjustmentResult global_bundle_adjust(BundleProblem& problem,
                                            const BundleAdjustmentOptions& options) {
  for (std::size_t k = 0; k < problem.keyframes.size(); ++k) {
    problem.keyframes[k].fixed = k == 0;
  }
  return bundle_adjust(problem, options);
}

}  // namespace stillslam
