#include "stillslam/optimize/bundle_adjuster.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <ceres/ceres.h>

#include "stillslam/optimize/line_manifold.hpp"
#include "stillslam/optimize/line_reprojection_cost.hpp"
#include "stillslam/optimize/reprojection_cost.hpp"
#include "stillslam/optimize/se3_manifold.hpp"
#include "stillslam/optimize/stop_flag_callback.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

std::size_t landmark_index(const BundleObservation& observation) {
  return observation.point_index;
}
std::size_t landmark_index(const BundleLineObservation& observation) {
  return observation.line_index;
}

// The checks every observation kind shares; `kind` names it in the message.
template <typename Observation>
void validate_observations(const std::vector<Observation>& observations, std::size_t keyframes,
                           std::size_t landmarks, const char* kind, const char* landmark_kind) {
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const Observation& observation = observations[i];
    const std::string where = std::string("bundle adjustment: ") + kind + " " + std::to_string(i);
    if (observation.keyframe_index >= keyframes) {
      throw Error(where + " names keyframe index " + std::to_string(observation.keyframe_index) +
                  " but the problem has " + std::to_string(keyframes) + " keyframes");
    }
    if (landmark_index(observation) >= landmarks) {
      throw Error(where + " names " + landmark_kind + " index " +
                  std::to_string(landmark_index(observation)) + " but the problem has " +
                  std::to_string(landmarks) + " " + landmark_kind + "s");
    }
    if (!(observation.measurement.inv_sigma2 > 0.0) || !(observation.measurement.weight > 0.0)) {
      throw Error(where + " has a non-positive inv_sigma2 or weight");
    }
  }
}

void validate(const BundleProblem& problem) {
  validate_observations(problem.observations, problem.keyframes.size(), problem.points.size(),
                        "observation", "point");
  validate_observations(problem.line_observations, problem.keyframes.size(), problem.lines.size(),
                        "line observation", "line");
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    if (problem.observations[i].measurement.is_stereo() && !(problem.bf > 0.0)) {
      throw Error("bundle adjustment: observation " + std::to_string(i) +
                  " is stereo-like (has u_right) but the problem's bf is " +
                  std::to_string(problem.bf) + "; Camera.bf must be positive");
    }
  }
}

struct PassOutcome {
  int iterations = 0;
  bool aborted = false;
  double initial_cost = 0.0;
  double final_cost = 0.0;
};

// Which observations of each kind take part in a pass (or passed the outlier test).
struct ObservationSet {
  std::vector<bool> points;
  std::vector<bool> lines;
};

// One kind's parameter blocks (`Size` doubles each, one after another in the solver's parameter
// buffer) and what a pass needs to know of them; the solver's steps over blocks are written once
// for every kind.
template <int Size>
struct ParameterBlocks {
  double* first = nullptr;
  std::size_t count = 0;
  std::vector<bool> fixed;
  std::vector<bool> used;  // in the current pass

  [[nodiscard]] double* block(std::size_t i) const { return first + i * Size; }

  // Marks the used blocks constant when fixed, gives them the manifold (when any); returns the
  // number of free ones.
  int configure(ceres::Problem& problem, ceres::Manifold* manifold) {
    int free = 0;
    for (std::size_t i = 0; i < count; ++i) {
      if (!used[i]) {
        continue;
      }
      if (manifold != nullptr) {
        problem.SetManifold(block(i), manifold);
      }
      if (fixed[i]) {
        problem.SetParameterBlockConstant(block(i));
      } else {
        ++free;
      }
    }
    return free;
  }

  void add_to_ordering(ceres::ParameterBlockOrdering& ordering, int group) {
    for (std::size_t i = 0; i < count; ++i) {
      if (used[i]) {
        ordering.AddElementToGroup(block(i), group);
      }
    }
  }
};

template <std::size_t Size>
void store(const std::array<double, Size>& values, double* block) {
  std::copy(values.begin(), values.end(), block);
}
void store(const Eigen::Vector3d& values, double* block) {
  std::copy_n(values.data(), 3, block);
}

// Owns the parameter blocks across passes; each pass builds its own ceres::Problem over the
// observations still active (Ceres cannot change a residual's kernel, and rebuilding is cheap
// next to the solve).
class BundleSolver {
 public:
  BundleSolver(const BundleProblem& problem, const BundleAdjustmentOptions& options)
      : problem_(problem), options_(options), intrinsics_(problem.camera, problem.bf) {
    // All blocks in one buffer, points first, then lines, then poses. Ceres eliminates a
    // group's blocks in address order (ParameterBlockOrdering keeps a std::set<double*>) and
    // points and lines share the eliminated group; the order of elimination changes the reduced
    // camera system's sums in their last bits. With a vector per kind, which kind went first
    // was wherever malloc had put the two vectors, and deterministic runs with lines were not
    // reproducible; in one buffer the order is the problem's own.
    parameters_.resize(3 * problem.points.size() + kLineAmbientSize * problem.lines.size() +
                       kSe3AmbientSize * problem.keyframes.size());
    double* next = parameters_.data();
    next = place(points_, problem.points, next);
    next = place(lines_, problem.lines, next);
    place(poses_, problem.keyframes, next);
    for (std::size_t p = 0; p < problem.points.size(); ++p) {
      store(problem.points[p].position_world, points_.block(p));
    }
    for (std::size_t l = 0; l < problem.lines.size(); ++l) {
      store(to_parameters(problem.lines[l].line_world), lines_.block(l));
    }
    for (std::size_t k = 0; k < problem.keyframes.size(); ++k) {
      store(to_parameters(problem.keyframes[k].T_camera_world), poses_.block(k));
    }
  }

  [[nodiscard]] ObservationSet all() const {
    return {std::vector<bool>(problem_.observations.size(), true),
            std::vector<bool>(problem_.line_observations.size(), true)};
  }

  PassOutcome run_pass(const ObservationSet& active, bool robust, int iterations) {
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem ceres_problem(problem_options);
    Residuals residuals{ceres_problem, {}, {}};
    poses_.used.assign(poses_.count, false);
    add_residuals(
        residuals, problem_.observations, active.points, points_, robust,
        [&](const BundleObservation& observation) {
          return make_reprojection_cost(intrinsics_, observation.measurement);
        },
        [&](const BundleObservation& observation) {
          return make_reprojection_loss(
              observation.measurement,
              chi2_threshold(observation.measurement, options_.chi2_mono, options_.chi2_stereo));
        });
    add_residuals(
        residuals, problem_.line_observations, active.lines, lines_, robust,
        [&](const BundleLineObservation& observation) {
          return std::make_unique<LineBundleCost>(problem_.camera, observation.measurement);
        },
        [&](const BundleLineObservation& observation) {
          return make_line_loss(observation.measurement, options_.line_huber_delta_px);
        });
    if (residuals.costs.empty()) {
      return {};
    }
    const int free_keyframes = poses_.configure(ceres_problem, &se3_manifold_);
    const int free_landmarks = points_.configure(ceres_problem, nullptr) +
                               lines_.configure(ceres_problem, &line_manifold_);
    if (free_keyframes == 0 && free_landmarks == 0) {
      return {};
    }

    ceres::Solver::Options solver_options;
    configure_linear_solver(free_keyframes, free_landmarks, solver_options);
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

  // True for the observations that pass the chi-square test (points also in front).
  [[nodiscard]] ObservationSet classify_inliers() const {
    ObservationSet inliers;
    inliers.points = classify(problem_.observations, [&](const BundleObservation& observation) {
      const Eigen::Vector3d point_camera =
          pose(observation) *
          Eigen::Map<const Eigen::Vector3d>(points_.block(observation.point_index));
      const std::optional<double> chi2 =
          reprojection_chi2(intrinsics_, point_camera, observation.measurement);
      return chi2.has_value() && *chi2 <= chi2_threshold(observation.measurement,
                                                         options_.chi2_mono, options_.chi2_stereo);
    });
    inliers.lines =
        classify(problem_.line_observations, [&](const BundleLineObservation& observation) {
          const double chi2 = line_chi2(problem_.camera, pose(observation),
                                        line_from_parameters(lines_.block(observation.line_index)),
                                        observation.measurement);
          return std::isfinite(chi2) && chi2 <= options_.chi2_line;
        });
    return inliers;
  }

  void write_back(BundleProblem& problem) const {
    for (std::size_t k = 0; k < poses_.count; ++k) {
      if (!problem.keyframes[k].fixed) {
        problem.keyframes[k].T_camera_world = se3_from_parameters(poses_.block(k));
      }
    }
    for (std::size_t p = 0; p < points_.count; ++p) {
      if (!problem.points[p].fixed) {
        problem.points[p].position_world = Eigen::Map<const Eigen::Vector3d>(points_.block(p));
      }
    }
    for (std::size_t l = 0; l < lines_.count; ++l) {
      if (!problem.lines[l].fixed) {
        problem.lines[l].line_world = line_from_parameters(lines_.block(l));
      }
    }
  }

 private:
  // Gives `blocks` the next blocks of the buffer, one per entry, with the entries' fixed flags;
  // returns where the following kind starts.
  template <int Size, typename Entry>
  static double* place(ParameterBlocks<Size>& blocks, const std::vector<Entry>& entries,
                       double* first) {
    blocks.first = first;
    blocks.count = entries.size();
    blocks.fixed.clear();
    for (const Entry& entry : entries) {
      blocks.fixed.push_back(entry.fixed);
    }
    return first + Size * entries.size();
  }

  struct Residuals {
    ceres::Problem& problem;
    std::vector<std::unique_ptr<ceres::CostFunction>> costs;
    std::vector<std::unique_ptr<ceres::LossFunction>> losses;
  };

  // One residual per active observation of one landmark kind, on its keyframe's pose and its
  // landmark; marks the blocks used.
  template <typename Observation, int Size, typename MakeCost, typename MakeLoss>
  void add_residuals(Residuals& residuals, const std::vector<Observation>& observations,
                     const std::vector<bool>& active, ParameterBlocks<Size>& landmarks, bool robust,
                     MakeCost make_cost, MakeLoss make_loss) {
    landmarks.used.assign(landmarks.count, false);
    for (std::size_t i = 0; i < observations.size(); ++i) {
      if (!active[i]) {
        continue;
      }
      const Observation& observation = observations[i];
      residuals.costs.push_back(make_cost(observation));
      ceres::LossFunction* loss = nullptr;
      if (robust) {
        residuals.losses.push_back(make_loss(observation));
        loss = residuals.losses.back().get();
      }
      const std::size_t landmark = landmark_index(observation);
      residuals.problem.AddResidualBlock(residuals.costs.back().get(), loss,
                                         poses_.block(observation.keyframe_index),
                                         landmarks.block(landmark));
      poses_.used[observation.keyframe_index] = true;
      landmarks.used[landmark] = true;
    }
  }

  template <typename Observation, typename IsInlier>
  static std::vector<bool> classify(const std::vector<Observation>& observations,
                                    IsInlier is_inlier) {
    std::vector<bool> inliers(observations.size(), false);
    for (std::size_t i = 0; i < observations.size(); ++i) {
      inliers[i] = is_inlier(observations[i]);
    }
    return inliers;
  }

  template <typename Observation>
  [[nodiscard]] SE3 pose(const Observation& observation) const {
    return se3_from_parameters(poses_.block(observation.keyframe_index));
  }

  void configure_linear_solver(int free_keyframes, int free_landmarks,
                               ceres::Solver::Options& solver_options) {
    if (free_keyframes == 0 || free_landmarks == 0) {
      // Nothing to eliminate (or nothing left after elimination): a plain sparse solve.
      solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      return;
    }
    const bool dense = options_.linear_solver == BundleLinearSolver::dense_schur ||
                       (options_.linear_solver == BundleLinearSolver::automatic &&
                        free_keyframes <= options_.dense_schur_max_keyframes);
    solver_options.linear_solver_type = dense ? ceres::DENSE_SCHUR : ceres::SPARSE_SCHUR;
    // Landmarks of both kinds first (eliminated; no residual links two of them), then poses:
    // the reduced camera system is 6 x keyframes.
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    points_.add_to_ordering(*ordering, 0);
    lines_.add_to_ordering(*ordering, 0);
    poses_.add_to_ordering(*ordering, 1);
    solver_options.linear_solver_ordering = ordering;
  }

  const BundleProblem& problem_;
  const BundleAdjustmentOptions& options_;
  ProjectionIntrinsics intrinsics_;
  Se3Manifold se3_manifold_;
  OrthonormalLineManifold line_manifold_;
  std::vector<double> parameters_;  // every block, in elimination order (see the constructor)
  ParameterBlocks<kSe3AmbientSize> poses_;
  ParameterBlocks<3> points_;
  ParameterBlocks<kLineAmbientSize> lines_;
};

bool stop_requested(const BundleAdjustmentOptions& options) {
  return options.stop_flag != nullptr && options.stop_flag->load(std::memory_order_relaxed);
}

std::vector<std::size_t> failed(const std::vector<bool>& inliers) {
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < inliers.size(); ++i) {
    if (!inliers[i]) {
      indices.push_back(i);
    }
  }
  return indices;
}

}  // namespace

BundleAdjustmentResult bundle_adjust(BundleProblem& problem,
                                     const BundleAdjustmentOptions& options) {
  validate(problem);
  BundleSolver solver(problem, options);
  BundleAdjustmentResult result;

  const PassOutcome first = solver.run_pass(solver.all(), true, options.first_pass_iterations);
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

  const ObservationSet inliers = solver.classify_inliers();
  result.outlier_observations = failed(inliers.points);
  result.outlier_line_observations = failed(inliers.lines);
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
