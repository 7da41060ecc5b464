// Optimiser timings: pose-only optimisation (hand-written LM against the same scheme on Ceres),
// from points alone and from points and lines (YPL-SLAM eq 9), and local bundle adjustment
// (ORB-SLAM2's two passes, dense and sparse Schur).
// Run: optimize_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <algorithm>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <ceres/ceres.h>

#include "optimize/ceres_point_line_scheme.hpp"
#include "optimize/synthetic_scene.hpp"
#include "stillslam/optimize/bundle_adjuster.hpp"
#include "stillslam/optimize/line_reprojection_cost.hpp"
#include "stillslam/optimize/point_line_pose_solver.hpp"
#include "stillslam/optimize/pose_optimizer.hpp"
#include "stillslam/optimize/reprojection_cost.hpp"
#include "stillslam/optimize/se3_manifold.hpp"

namespace stillslam {
namespace {

struct PoseBenchScene {
  SE3 initial_T_camera_world;
  std::vector<PoseObservation> observations;
};

// A frame seeing `count` points, 60 % stereo-like, 10 % gross outliers, 5 cm / 2 deg off.
PoseBenchScene make_pose_scene(int count) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> octave(0, 3);
  const SE3 truth = test::synthetic_keyframe_pose(2, 0.2);
  PoseBenchScene scene;
  scene.initial_T_camera_world = test::perturb(truth, 0.05, 0.035, rng);
  while (static_cast<int>(scene.observations.size()) < count) {
    const Eigen::Vector3d point = truth.inverse() * test::synthetic_point(rng, -1.5, 1.5);
    auto measurement = test::observe(test::synthetic_camera(), test::kSyntheticBf, truth, point,
                                     unit(rng) < 0.6, octave(rng), rng);
    if (!measurement) {
      continue;
    }
    if (unit(rng) < 0.1) {
      test::make_gross_outlier(*measurement, 30.0, rng);
    }
    scene.observations.push_back({point, *measurement, false});
  }
  return scene;
}

void BM_PoseOnlyHandWrittenLM(benchmark::State& state) {
  const PoseBenchScene scene = make_pose_scene(static_cast<int>(state.range(0)));
  int inliers = 0;
  for (auto _ : state) {
    std::vector<PoseObservation> observations = scene.observations;
    const PoseOptimizationResult result = optimize_pose(
        scene.initial_T_camera_world, test::synthetic_camera(), test::kSyntheticBf, observations);
    inliers = result.inlier_count;
    benchmark::DoNotOptimize(result);
  }
  state.counters["inliers"] = inliers;
}
BENCHMARK(BM_PoseOnlyHandWrittenLM)->Arg(100)->Arg(200)->Arg(300)->Unit(benchmark::kMicrosecond);

// One round of the Ceres schemes below: at most 10 iterations, dense QR, one thread.
SE3 solve_ceres_round(ceres::Problem& problem, Se3Parameters& pose) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 10;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return se3_from_parameters(pose.data());
}

// Flags the points outside the 95 % chi-square gates at the pose; returns the inliers.
int classify_points(const ProjectionIntrinsics& intrinsics, const SE3& T_camera_world,
                    std::vector<PoseObservation>& observations) {
  int inliers = 0;
  for (PoseObservation& observation : observations) {
    const auto chi2 = reprojection_chi2(intrinsics, T_camera_world * observation.point_world,
                                        observation.measurement);
    observation.is_outlier =
        !chi2 || *chi2 > chi2_threshold(observation.measurement, kChi2Mono95, kChi2Stereo95);
    inliers += observation.is_outlier ? 0 : 1;
  }
  return inliers;
}

// The same 4 x 10 scheme with Ceres (points constant, one problem per round): the alternative
// pose_optimizer.cpp was measured against.
int ceres_pose_only(const PoseBenchScene& scene, std::vector<PoseObservation>& observations) {
  const ProjectionIntrinsics intrinsics(test::synthetic_camera(), test::kSyntheticBf);
  Se3Manifold manifold;
  std::vector<Eigen::Vector3d> points;
  points.reserve(observations.size());
  for (const PoseObservation& observation : observations) {
    points.push_back(observation.point_world);
  }
  int inliers = 0;
  Se3Parameters pose{};
  for (int round = 0; round < 4; ++round) {
    pose = to_parameters(scene.initial_T_camera_world);
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    std::vector<std::unique_ptr<ceres::CostFunction>> costs;
    std::vector<std::unique_ptr<ceres::LossFunction>> losses;
    for (std::size_t i = 0; i < observations.size(); ++i) {
      if (observations[i].is_outlier) {
        continue;
      }
      const KeypointMeasurement& m = observations[i].measurement;
      costs.push_back(make_reprojection_cost(intrinsics, m));
      ceres::LossFunction* loss = nullptr;
      if (round < 3) {
        losses.push_back(make_reprojection_loss(m, chi2_threshold(m, kChi2Mono95, kChi2Stereo95)));
        loss = losses.back().get();
      }
      problem.AddResidualBlock(costs.back().get(), loss, pose.data(), points[i].data());
      problem.SetParameterBlockConstant(points[i].data());
    }
    problem.SetManifold(pose.data(), &manifold);
    const SE3 T_camera_world = solve_ceres_round(problem, pose);
    inliers = classify_points(intrinsics, T_camera_world, observations);
  }
  return inliers;
}

void BM_PoseOnlyCeres(benchmark::State& state) {
  const PoseBenchScene scene = make_pose_scene(static_cast<int>(state.range(0)));
  int inliers = 0;
  for (auto _ : state) {
    std::vector<PoseObservation> observations = scene.observations;
    inliers = ceres_pose_only(scene, observations);
    benchmark::DoNotOptimize(inliers);
  }
  state.counters["inliers"] = inliers;
}
BENCHMARK(BM_PoseOnlyCeres)->Arg(200)->Unit(benchmark::kMicrosecond);

// A frame seeing 200 points (as above) and `lines` map lines, 0.7 px noise, 15 % of the lines
// wrong matches moved 20-40 px sideways: a Bonn frame tracks ~200 points and 30-80 lines.
struct PointLineBenchScene {
  PoseBenchScene points;
  std::vector<LineObservation> lines;
};

PointLineBenchScene make_point_line_scene(int lines) {
  PointLineBenchScene scene{make_pose_scene(200), {}};
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const SE3 truth = test::synthetic_keyframe_pose(2, 0.2);
  while (static_cast<int>(scene.lines.size()) < lines) {
    const LineSegment3d segment = test::random_segment(rng);
    auto measurement = test::observe_segment(test::synthetic_camera(), truth, segment, 0.7, rng);
    if (!measurement) {
      continue;
    }
    if (unit(rng) < 0.15) {
      const Eigen::Vector2d direction = (measurement->end - measurement->start).normalized();
      const Eigen::Vector2d shift =
          (20.0 + 20.0 * unit(rng)) * Eigen::Vector2d(-direction.y(), direction.x());
      measurement->start += shift;
      measurement->end += shift;
    }
    scene.lines.push_back({segment.line(), *measurement, false});
  }
  return scene;
}

// Times `solve(scene, points, lines)` (returns the inliers) on fresh copies of the observations.
template <typename Solve>
void time_point_line_pose(benchmark::State& state, const Solve& solve) {
  const PointLineBenchScene scene = make_point_line_scene(static_cast<int>(state.range(0)));
  int inliers = 0;
  for (auto _ : state) {
    std::vector<PoseObservation> points = scene.points.observations;
    std::vector<LineObservation> lines = scene.lines;
    inliers = solve(scene, points, lines);
    benchmark::DoNotOptimize(inliers);
  }
  state.counters["inliers"] = inliers;
}

void BM_PointLinePoseHandWrittenLM(benchmark::State& state) {
  time_point_line_pose(state, [](const PointLineBenchScene& scene,
                                 std::vector<PoseObservation>& points,
                                 std::vector<LineObservation>& lines) {
    const PointLinePoseResult result =
        optimize_pose_points_lines(scene.points.initial_T_camera_world, test::synthetic_camera(),
                                   test::kSyntheticBf, points, lines, {1.0, 0.5});
    return result.point_inliers + result.line_inliers;
  });
}
BENCHMARK(BM_PointLinePoseHandWrittenLM)->Arg(40)->Arg(80)->Unit(benchmark::kMicrosecond);

// What the tracker ran before: the same scheme on Ceres, one problem per round, with Ceres's
// default tolerances (tests/optimize/ceres_point_line_scheme.hpp).
int ceres_point_line_pose(const PointLineBenchScene& scene, std::vector<PoseObservation>& points,
                          std::vector<LineObservation>& lines) {
  static_cast<void>(test::ceres_point_line_scheme(scene.points.initial_T_camera_world,
                                                  test::synthetic_camera(), test::kSyntheticBf,
                                                  points, lines, {1.0, 0.5}));
  const auto inliers = [](const auto& kind) {
    return static_cast<int>(
        std::count_if(kind.begin(), kind.end(), [](const auto& o) { return !o.is_outlier; }));
  };
  return inliers(points) + inliers(lines);
}

void BM_PointLinePoseCeres(benchmark::State& state) {
  time_point_line_pose(state, ceres_point_line_pose);
}
BENCHMARK(BM_PointLinePoseCeres)->Arg(40)->Arg(80)->Unit(benchmark::kMicrosecond);

// Local BA: 10 keyframes (the first fixed), 1000 points, each seen by 5 keyframes.
void BM_LocalBundleAdjustment(benchmark::State& state) {
  test::SyntheticBundleSpec spec;
  spec.keyframes = 10;
  spec.points = 1000;
  spec.max_observations_per_point = 5;
  spec.min_observations_per_point = 5;
  spec.keyframe_spacing = 0.1;
  spec.gross_outlier_fraction = 0.02;
  const test::SyntheticBundle bundle = test::make_synthetic_bundle(spec);
  BundleAdjustmentOptions options;
  options.linear_solver =
      state.range(0) == 0 ? BundleLinearSolver::dense_schur : BundleLinearSolver::sparse_schur;
  std::size_t outliers = 0;
  for (auto _ : state) {
    BundleProblem problem = bundle.problem;
    const BundleAdjustmentResult result = bundle_adjust(problem, options);
    outliers = result.outlier_observations.size();
    benchmark::DoNotOptimize(result);
  }
  state.counters["observations"] = static_cast<double>(bundle.problem.observations.size());
  state.counters["outliers"] = static_cast<double>(outliers);
  state.SetLabel(state.range(0) == 0 ? "dense_schur" : "sparse_schur");
}
BENCHMARK(BM_LocalBundleAdjustment)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stillslam

BENCHMARK_MAIN();
