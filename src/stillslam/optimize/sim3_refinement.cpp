#include "stillslam/optimize/sim3_refinement.hpp"

#include <cmath>
#include <memory>

#include <ceres/autodiff_cost_function.h>
#include <ceres/ceres.h>

#include "stillslam/optimize/sim3_parameters.hpp"

namespace stillslam {
namespace {

struct Intrinsics {
  double fx, fy, cx, cy;
  explicit Intrinsics(const PinholeCamera& camera)
      : fx(camera.fx()), fy(camera.fy()), cx(camera.cx()), cy(camera.cy()) {}
};

// Both reprojections of one pair, each whitened by its keypoint's sigma.
struct PairReprojectionResidual {
  solve::PointPairObservation pair;
  Intrinsics camera_a;
  Intrinsics camera_b;

  template <typename T>
  static void project(const Intrinsics& camera, const Eigen::Matrix<T, 3, 1>& point,
                      const Eigen::Vector2d& pixel, double sigma2, T* residual) {
    const double inverse_sigma = 1.0 / std::sqrt(sigma2);
    residual[0] =
        (T(camera.fx) * point.x() / point.z() + T(camera.cx) - T(pixel.x())) * T(inverse_sigma);
    residual[1] =
        (T(camera.fy) * point.y() / point.z() + T(camera.cy) - T(pixel.y())) * T(inverse_sigma);
  }

  template <typename T>
  bool operator()(const T* parameters, T* residual) const {
    const Sim3Of<T> S_a_b = Sim3Of<T>::from(parameters);
    const Eigen::Matrix<T, 3, 1> in_a = S_a_b * pair.point_b.cast<T>();
    const Eigen::Matrix<T, 3, 1> in_b = S_a_b.inverse() * pair.point_a.cast<T>();
    project(camera_a, in_a, pair.pixel_a, pair.sigma2_a, residual);
    project(camera_b, in_b, pair.pixel_b, pair.sigma2_b, residual + 2);
    return true;
  }
};

void solve_over(std::span<const solve::PointPairObservation> pairs, const std::vector<bool>& use,
                const PinholeCamera& camera_a, const PinholeCamera& camera_b, double chi2,
                int iterations, Sim3Parameters& parameters) {
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  Sim3Manifold manifold;
  bool any = false;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (!use[i]) {
      continue;
    }
    auto* cost = new ceres::AutoDiffCostFunction<PairReprojectionResidual, 4, kSim3ParameterSize>(
        new PairReprojectionResidual{pairs[i], Intrinsics(camera_a), Intrinsics(camera_b)});
    problem.AddResidualBlock(cost, new ceres::HuberLoss(std::sqrt(chi2)), parameters.data());
    any = true;
  }
  if (!any) {
    return;
  }
  problem.SetManifold(parameters.data(), &manifold);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
}

}  // namespace

Sim3RefinementResult refine_sim3(std::span<const solve::PointPairObservation> pairs,
                                 const std::vector<bool>& inliers, const PinholeCamera& camera_a,
                                 const PinholeCamera& camera_b, const Sim3& initial,
                                 const Sim3RefinementSettings& settings) {
  Sim3Parameters parameters = to_parameters(initial);
  std::vector<bool> use(pairs.size(), false);
  for (std::size_t i = 0; i < pairs.size() && i < inliers.size(); ++i) {
    use[i] = inliers[i];
  }
  solve_over(pairs, use, camera_a, camera_b, settings.chi2, settings.first_iterations, parameters);
  std::vector<bool> gated(pairs.size(), false);
  solve::gate_inliers(pairs, camera_a, camera_b, sim3_from_parameters(parameters.data()),
                      settings.chi2, gated);
  bool dropped = false;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (use[i] && !gated[i]) {
      use[i] = false;
      dropped = true;
    }
  }
  solve_over(pairs, use, camera_a, camera_b, settings.chi2,
             dropped ? settings.second_iterations_after_drop : settings.second_iterations,
             parameters);
  Sim3RefinementResult result;
  result.S_a_b = sim3_from_parameters(parameters.data());
  result.inliers.assign(pairs.size(), false);
  solve::gate_inliers(pairs, camera_a, camera_b, result.S_a_b, settings.chi2, result.inliers);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    result.inliers[i] = result.inliers[i] && use[i];
    result.inlier_count += result.inliers[i] ? 1 : 0;
  }
  return result;
}

}  // namespace stillslam
