// Lines in bundle adjustment (YPL-SLAM section 3.5): the orthonormal 4-dof manifold keeps the
// Plücker constraint and its Jacobians match finite differences; the line term's Jacobian for
// the line block matches finite differences through the manifold; a BA over lines recovers
// perturbed poses and lines, and reports wrong line matches as outliers; a points-and-lines solve
// is bit-for-bit the same wherever the heap puts the solver's blocks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "optimize/synthetic_scene.hpp"
#include "stillslam/optimize/bundle_adjuster.hpp"
#include "stillslam/optimize/line_manifold.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

// Central differences of f(Plus(x, delta)) in each tangent direction at delta = 0; f maps line
// parameters to a fixed-size vector.
template <int kRows, typename Function>
Eigen::Matrix<double, kRows, kLineTangentSize> tangent_differences(const LineParameters& x,
                                                                   Function f) {
  constexpr double kStep = 1e-6;
  const OrthonormalLineManifold manifold;
  Eigen::Matrix<double, kRows, kLineTangentSize> numeric;
  for (int k = 0; k < kLineTangentSize; ++k) {
    Vector4d delta = Vector4d::Zero();
    delta(k) = kStep;
    LineParameters forward;
    LineParameters backward;
    manifold.Plus(x.data(), delta.data(), forward.data());
    delta(k) = -kStep;
    manifold.Plus(x.data(), delta.data(), backward.data());
    numeric.col(k) = (f(forward) - f(backward)) / (2.0 * kStep);
  }
  return numeric;
}

LineParameters random_line_parameters(std::mt19937& rng) {
  return to_parameters(test::random_segment(rng).line());
}

TEST(OrthonormalLineManifold, PlusKeepsThePluckerConstraintAndMinusInvertsIt) {
  std::mt19937 rng(41);
  // Steps of a Gauss-Newton iteration, within the chart where Minus inverts Plus (a step past
  // w2 = 0 would flip the representation of the line).
  std::normal_distribution<double> step(0.0, 0.05);
  const OrthonormalLineManifold manifold;
  for (int trial = 0; trial < 50; ++trial) {
    const LineParameters x = random_line_parameters(rng);
    const Vector4d delta(step(rng), step(rng), step(rng), step(rng));
    LineParameters y;
    ASSERT_TRUE(manifold.Plus(x.data(), delta.data(), y.data()));
    const PluckerLine moved = line_from_parameters(y.data());
    EXPECT_LT(std::abs(moved.moment().dot(moved.direction())), 1e-12);
    EXPECT_NEAR(moved.direction().norm(), 1.0, 1e-12);
    Vector4d back;
    ASSERT_TRUE(manifold.Minus(y.data(), x.data(), back.data()));
    EXPECT_LT((back - delta).norm(), 1e-9) << "trial " << trial;
    // A zero step changes nothing.
    LineParameters same;
    const Vector4d zero = Vector4d::Zero();
    ASSERT_TRUE(manifold.Plus(x.data(), zero.data(), same.data()));
    for (int i = 0; i < kLineAmbientSize; ++i) {
      EXPECT_NEAR(same[i], x[i], 1e-12);
    }
  }
}

TEST(OrthonormalLineManifold, PlusAndMinusJacobiansMatchFiniteDifferences) {
  std::mt19937 rng(42);
  const OrthonormalLineManifold manifold;
  for (int trial = 0; trial < 20; ++trial) {
    const LineParameters x = random_line_parameters(rng);
    Eigen::Matrix<double, kLineAmbientSize, kLineTangentSize, Eigen::RowMajor> plus_jacobian;
    ASSERT_TRUE(manifold.PlusJacobian(x.data(), plus_jacobian.data()));
    const Eigen::Matrix<double, kLineAmbientSize, kLineTangentSize> numeric =
        tangent_differences<kLineAmbientSize>(
            x, [](const LineParameters& p) { return Eigen::Map<const Vector6d>(p.data()).eval(); });
    EXPECT_LT((plus_jacobian - numeric).norm(), 1e-6 * (1.0 + numeric.norm()));
    Eigen::Matrix<double, kLineTangentSize, kLineAmbientSize, Eigen::RowMajor> minus_jacobian;
    ASSERT_TRUE(manifold.MinusJacobian(x.data(), minus_jacobian.data()));
    EXPECT_LT((minus_jacobian * plus_jacobian - Eigen::Matrix4d::Identity()).norm(), 1e-9);
  }
}

TEST(LineBundleCost, LineJacobianMatchesFiniteDifferencesThroughTheManifold) {
  const PinholeCamera camera = test::synthetic_camera();
  std::mt19937 rng(43);
  const SE3 pose = test::synthetic_keyframe_pose(2, 0.2);
  const OrthonormalLineManifold line_manifold;
  int tested = 0;
  while (tested < 20) {
    const LineSegment3d segment = test::random_segment(rng);
    const auto measurement = test::observe_segment(camera, pose, segment, 1.0, rng);
    if (!measurement) {
      continue;
    }
    const LineBundleCost cost(camera, *measurement);
    const Se3Parameters x_pose = to_parameters(pose);
    const LineParameters x_line = to_parameters(segment.line());
    const double* parameters[] = {x_pose.data(), x_line.data()};
    Eigen::Vector2d residual;
    Eigen::Matrix<double, 2, kSe3AmbientSize, Eigen::RowMajor> j_pose;
    Eigen::Matrix<double, 2, kLineAmbientSize, Eigen::RowMajor> j_line;
    double* jacobians[] = {j_pose.data(), j_line.data()};
    ASSERT_TRUE(cost.Evaluate(parameters, residual.data(), jacobians));
    // The true line: the residual is the measurement noise only.
    EXPECT_LT(residual.norm(), 6.0);
    Eigen::Matrix<double, kLineAmbientSize, kLineTangentSize, Eigen::RowMajor> plus_jacobian;
    line_manifold.PlusJacobian(x_line.data(), plus_jacobian.data());
    const Eigen::Matrix<double, 2, kLineTangentSize> tangent_jacobian = j_line * plus_jacobian;
    const Eigen::Matrix<double, 2, kLineTangentSize> numeric =
        tangent_differences<2>(x_line, [&](const LineParameters& p) {
          const double* moved[] = {x_pose.data(), p.data()};
          Eigen::Vector2d r;
          EXPECT_TRUE(cost.Evaluate(moved, r.data(), nullptr));
          return r;
        });
    EXPECT_LT((tangent_jacobian - numeric).norm(), 1e-4 * (1.0 + numeric.norm()));
    // The pose block is the pose-only cost's, checked there; here only that it is the same.
    const LineReprojectionCost pose_only(camera, segment.line(), *measurement);
    Eigen::Matrix<double, 2, kSe3AmbientSize, Eigen::RowMajor> j_pose_only;
    double* pose_only_jacobians[] = {j_pose_only.data()};
    Eigen::Vector2d pose_only_residual;
    ASSERT_TRUE(pose_only.Evaluate(parameters, pose_only_residual.data(), pose_only_jacobians));
    EXPECT_LT((j_pose_only - j_pose).norm(), 1e-9 * (1.0 + j_pose.norm()));
    EXPECT_LT((pose_only_residual - residual).norm(), 1e-12);
    ++tested;
  }
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

// The widest angle between the planes through the line and the observing cameras' centres. A
// line (nearly) in one plane with all of them, e.g. one along the sweep, has no observable depth
// from endpoint distances, in any parameterisation; such lines are left out of the scenes.
double largest_plane_angle(const LineSegment3d& segment,
                           const std::vector<BundleLineObservation>& observations,
                           const std::vector<SE3>& poses) {
  std::vector<Eigen::Vector3d> normals;
  for (const BundleLineObservation& observation : observations) {
    const Eigen::Vector3d centre = poses[observation.keyframe_index].inverse().translation();
    normals.push_back((segment.start - centre).cross(segment.end - centre));
  }
  double widest = 0.0;
  for (const Eigen::Vector3d& a : normals) {
    for (const Eigen::Vector3d& b : normals) {
      widest = std::max(widest, angle_between(a, b));
    }
  }
  return widest;
}

// Keyframes along a sweep looking at a box of segments, observed with 0.7 px endpoint noise;
// poses (but the first two, which fix the gauge and the scale) and lines perturbed.
struct LineBundle {
  std::vector<SE3> true_poses;
  std::vector<LineSegment3d> true_segments;
  std::vector<bool> is_wrong_match;  // per line observation
  BundleProblem problem;
};

LineBundle make_line_bundle(int keyframes, int lines, double wrong_fraction, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  LineBundle bundle;
  BundleProblem& problem = bundle.problem;
  problem.camera = test::synthetic_camera();
  problem.bf = test::kSyntheticBf;
  const double spacing = 0.2;
  const double x_max = (keyframes - 1) * spacing;
  const Eigen::Vector3d target(0.5 * x_max, 0.0, 2.3);
  for (int k = 0; k < keyframes; ++k) {
    bundle.true_poses.push_back(test::synthetic_keyframe_pose(k, spacing, target));
    const bool fixed = k < 2;
    problem.keyframes.push_back({static_cast<std::uint64_t>(k),
                                 fixed ? bundle.true_poses.back()
                                       : test::perturb(bundle.true_poses.back(), 0.02, 0.01, rng),
                                 fixed});
  }
  while (static_cast<int>(problem.lines.size()) < lines) {
    const LineSegment3d segment = test::random_segment(rng, -0.8, x_max + 0.8);
    std::vector<BundleLineObservation> observations;
    for (int k = 0; k < keyframes; ++k) {
      if (auto measurement =
              test::observe_segment(problem.camera, bundle.true_poses[k], segment, 0.7, rng)) {
        observations.push_back({static_cast<std::size_t>(k), problem.lines.size(), *measurement});
      }
    }
    if (observations.size() < 3 ||
        largest_plane_angle(segment, observations, bundle.true_poses) < 0.1) {
      continue;
    }
    // The line's endpoints moved by ~9 cm each.
    const LineSegment3d perturbed{segment.start + test::gaussian_vector(rng, 0.05),
                                  segment.end + test::gaussian_vector(rng, 0.05)};
    problem.lines.push_back({problem.lines.size(), perturbed.line(), false});
    bundle.true_segments.push_back(segment);
    for (BundleLineObservation& observation : observations) {
      const bool wrong = unit(rng) < wrong_fraction;
      if (wrong) {  // a wrong match: the segment 20-40 px sideways
        LineMeasurement& m = observation.measurement;
        const Eigen::Vector2d direction = (m.end - m.start).normalized();
        const Eigen::Vector2d normal(-direction.y(), direction.x());
        const double shift = 20.0 + 20.0 * unit(rng);
        m.start += shift * normal;
        m.end += shift * normal;
      }
      bundle.is_wrong_match.push_back(wrong);
      problem.line_observations.push_back(observation);
    }
  }
  return bundle;
}

double worst_centre_error(const LineBundle& bundle) {
  double worst = 0.0;
  for (std::size_t k = 0; k < bundle.true_poses.size(); ++k) {
    worst = std::max(worst, (bundle.problem.keyframes[k].T_camera_world.inverse().translation() -
                             bundle.true_poses[k].inverse().translation())
                                .norm());
  }
  return worst;
}

// Median distance of the true endpoints from their estimated lines.
double median_line_distance(const LineBundle& bundle) {
  std::vector<double> distances;
  for (std::size_t l = 0; l < bundle.true_segments.size(); ++l) {
    const PluckerLine& estimate = bundle.problem.lines[l].line_world;
    distances.push_back(estimate.distance_to(bundle.true_segments[l].start));
    distances.push_back(estimate.distance_to(bundle.true_segments[l].end));
  }
  std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
  return distances[distances.size() / 2];
}

// Worst difference of camera centres between two solutions of the same problem.
double worst_centre_difference(const BundleProblem& a, const BundleProblem& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
    worst = std::max(worst, (a.keyframes[k].T_camera_world.inverse().translation() -
                             b.keyframes[k].T_camera_world.inverse().translation())
                                .norm());
  }
  return worst;
}

TEST(BundleAdjusterWithLines, LinesAloneRecoverPerturbedPosesAndLines) {
  LineBundle bundle = make_line_bundle(6, 80, 0.0, 44);
  // The same measurements solved from the truth: where the noise puts the optimum.
  LineBundle from_truth = bundle;
  for (std::size_t k = 0; k < bundle.true_poses.size(); ++k) {
    from_truth.problem.keyframes[k].T_camera_world = bundle.true_poses[k];
  }
  for (std::size_t l = 0; l < bundle.true_segments.size(); ++l) {
    from_truth.problem.lines[l].line_world = bundle.true_segments[l].line();
  }
  const double centre_before = worst_centre_error(bundle);
  const double distance_before = median_line_distance(bundle);
  ASSERT_GT(centre_before, 0.02);

  const BundleAdjustmentResult result = bundle_adjust(bundle.problem);
  bundle_adjust(from_truth.problem);

  const double centre_after = worst_centre_error(bundle);
  const double distance_after = median_line_distance(bundle);
  const double from_truth_gap = worst_centre_difference(bundle.problem, from_truth.problem);
  std::cout << "[ lines BA ] " << bundle.problem.line_observations.size()
            << " line observations of " << bundle.problem.lines.size()
            << " lines: worst camera centre error " << centre_before << " -> " << centre_after
            << " m (" << worst_centre_error(from_truth)
            << " m solved from the truth, the noise's share; the two solutions " << from_truth_gap
            << " m apart), median endpoint-to-line distance " << distance_before << " -> "
            << distance_after << " m (" << median_line_distance(from_truth)
            << " m from the truth), " << result.outlier_line_observations.size() << " outliers\n";
  EXPECT_LT(centre_after, 0.3 * centre_before);
  EXPECT_LT(distance_after, 0.3 * distance_before);
  // The perturbed start reaches the optimum the truth reaches.
  EXPECT_LT(from_truth_gap, 1e-3);
  EXPECT_LT(distance_after, 1.5 * median_line_distance(from_truth) + 1e-3);
  // Every solved line satisfies the Plücker constraint.
  for (const BundleLine& line : bundle.problem.lines) {
    EXPECT_LT(std::abs(line.line_world.constraint_residual()), 1e-12);
  }
  // A chi-square gate at 95 %: about 5 % of correct observations fail it, never most.
  EXPECT_LT(result.outlier_line_observations.size(),
            0.12 * bundle.problem.line_observations.size());
}

// Points and lines in one problem: 150 points of the point scene's sweep of 6 keyframes (the
// line bundle's, which must have been made with 6 keyframes).
void add_points(LineBundle& bundle) {
  test::SyntheticBundleSpec spec;
  spec.keyframes = 6;
  spec.keyframe_spacing = 0.2;
  spec.points = 150;
  const test::SyntheticBundle points = test::make_synthetic_bundle(spec);
  // The point observations were made from the point scene's own sweep: use its poses as truth.
  bundle.problem.points = points.problem.points;
  bundle.problem.observations = points.problem.observations;
  for (std::size_t k = 0; k < bundle.problem.keyframes.size(); ++k) {
    ASSERT_LT((points.true_T_camera_world[k].inverse().translation() -
               bundle.true_poses[k].inverse().translation())
                  .norm(),
              1e-9)
        << "both scenes must share the keyframe sweep";
  }
}

TEST(BundleAdjusterWithLines, WrongLineMatchesAreReportedAsOutliers) {
  LineBundle bundle = make_line_bundle(6, 80, 0.1, 45);
  ASSERT_NO_FATAL_FAILURE(add_points(bundle));

  const BundleAdjustmentResult result = bundle_adjust(bundle.problem);

  std::size_t wrong = 0;
  std::size_t wrong_flagged = 0;
  std::size_t right_flagged = 0;
  std::vector<bool> flagged(bundle.problem.line_observations.size(), false);
  for (const std::size_t o : result.outlier_line_observations) {
    flagged[o] = true;
  }
  for (std::size_t o = 0; o < flagged.size(); ++o) {
    wrong += bundle.is_wrong_match[o] ? 1 : 0;
    (bundle.is_wrong_match[o] ? wrong_flagged : right_flagged) += flagged[o] ? 1 : 0;
  }
  std::cout << "[ points+lines BA ] " << wrong << " wrong line matches, " << wrong_flagged
            << " flagged; " << right_flagged << " right ones flagged of " << flagged.size() - wrong
            << "; worst camera centre error " << worst_centre_error(bundle) << " m\n";
  ASSERT_GT(wrong, 0u);
  EXPECT_EQ(wrong_flagged, wrong);
  EXPECT_LT(right_flagged, 0.12 * (flagged.size() - wrong));
  EXPECT_LT(worst_centre_error(bundle), 0.005);
}

// Bit-for-bit equal solutions of one points-and-lines problem, whatever the heap looked like
// when the solver allocated its parameter blocks. Ceres eliminates one group's blocks in address
// order, and points and lines share the eliminated group: with each kind in a vector of its own,
// which kind went first depended on where malloc put the two vectors, and so did the last bits
// of the solution (deterministic runs with lines parted after a few keyframes). The heap is
// reshaped before each solve by holding blocks of sizes around the solver's own.
TEST(BundleAdjusterWithLines, PointsAndLinesSolveTheSameWhereverTheHeapPutsThem) {
  LineBundle bundle = make_line_bundle(6, 80, 0.0, 47);
  ASSERT_NO_FATAL_FAILURE(add_points(bundle));
  const BundleProblem& problem = bundle.problem;

  BundleProblem first = problem;
  bundle_adjust(first);
  std::vector<std::vector<char>> held;
  for (int trial = 0; trial < 40; ++trial) {
    held.emplace_back(static_cast<std::size_t>(1 + 512 * trial));  // a hole-maker of its own size
    if (trial % 3 == 0) {
      held.erase(held.begin());  // and a freed hole before it
    }
    BundleProblem again = problem;
    bundle_adjust(again);
    for (std::size_t k = 0; k < first.keyframes.size(); ++k) {
      ASSERT_EQ(first.keyframes[k].T_camera_world.translation(),
                again.keyframes[k].T_camera_world.translation())
          << "trial " << trial << ", keyframe " << k;
      ASSERT_EQ(first.keyframes[k].T_camera_world.rotation().coeffs(),
                again.keyframes[k].T_camera_world.rotation().coeffs())
          << "trial " << trial << ", keyframe " << k;
    }
    for (std::size_t l = 0; l < first.lines.size(); ++l) {
      ASSERT_EQ(first.lines[l].line_world.direction(), again.lines[l].line_world.direction());
      ASSERT_EQ(first.lines[l].line_world.moment(), again.lines[l].line_world.moment());
    }
    for (std::size_t p = 0; p < first.points.size(); ++p) {
      ASSERT_EQ(first.points[p].position_world, again.points[p].position_world);
    }
  }
}

TEST(BundleAdjusterWithLines, ALineObservationNamingAMissingLineIsAnError) {
  LineBundle bundle = make_line_bundle(4, 10, 0.0, 46);
  bundle.problem.line_observations.front().line_index = bundle.problem.lines.size();
  EXPECT_THROW(bundle_adjust(bundle.problem), Error);
}

}  // namespace
}  // namespace stillslam
