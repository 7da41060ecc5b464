// Analytic Jacobians of the residuals against Ceres' central numeric differentiation through the
// manifold's Plus (so both sides are derivatives with respect to the same tangent delta).
#include <array>
#include <random>

#include <ceres/numeric_diff_cost_function.h>
#include <gtest/gtest.h>

#include "optimize/synthetic_scene.hpp"
#include "stillslam/optimize/pose_graph_cost.hpp"
#include "stillslam/optimize/reprojection_cost.hpp"
#include "stillslam/optimize/se3_jacobians.hpp"
#include "stillslam/optimize/se3_manifold.hpp"

namespace stillslam {
namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The residual of `cost` at (Plus(pose, delta), point): what the analytic Jacobian differentiates.
struct ReprojectionAtDelta {
  const ceres::CostFunction* cost;
  const double* pose;
  bool operator()(const double* delta, const double* point, double* residual) const {
    Se3Parameters perturbed{};
    Se3Manifold().Plus(pose, delta, perturbed.data());
    const std::array<const double*, 2> parameters{perturbed.data(), point};
    return cost->Evaluate(parameters.data(), residual, nullptr);
  }
};

template <int kDim>
void expect_reprojection_jacobians_match(bool stereo) {
  std::mt19937 rng(11);
  const ProjectionIntrinsics intrinsics(test::synthetic_camera(), test::kSyntheticBf);
  for (int trial = 0; trial < 25; ++trial) {
    const SE3 T_camera_world = test::perturb(SE3(), 0.5, 0.4, rng);
    const Eigen::Vector3d point_world =
        T_camera_world.inverse() *
        (Eigen::Vector3d(0.0, 0.0, 3.0) + test::gaussian_vector(rng, 0.8));
    KeypointMeasurement measurement;
    measurement.pixel = Eigen::Vector2d(300.0, 200.0) + test::gaussian_vector(rng, 20.0).head<2>();
    if (stereo) {
      measurement.u_right = measurement.pixel.x() - 12.0;
    }
    measurement.inv_sigma2 = 1.0 / 1.44;
    measurement.weight = 0.7;
    const ReprojectionCost<kDim> analytic(intrinsics, measurement);
    const Se3Parameters pose = to_parameters(T_camera_world);

    std::array<double, kDim> residual{};
    Eigen::Matrix<double, kDim, kSe3AmbientSize, Eigen::RowMajor> j_pose;
    Eigen::Matrix<double, kDim, 3, Eigen::RowMajor> j_point;
    std::array<double*, 2> jacobians{j_pose.data(), j_point.data()};
    const std::array<const double*, 2> parameters{pose.data(), point_world.data()};
    ASSERT_TRUE(analytic.Evaluate(parameters.data(), residual.data(), jacobians.data()));

    ReprojectionAtDelta functor{&analytic, pose.data()};
    const ceres::NumericDiffCostFunction<ReprojectionAtDelta, ceres::CENTRAL, kDim, 6, 3> numeric(
        &functor, ceres::DO_NOT_TAKE_OWNERSHIP);
    const std::array<double, 6> zero{};
    std::array<double, kDim> numeric_residual{};
    Eigen::Matrix<double, kDim, 6, Eigen::RowMajor> n_pose;
    Eigen::Matrix<double, kDim, 3, Eigen::RowMajor> n_point;
    std::array<double*, 2> numeric_jacobians{n_pose.data(), n_point.data()};
    const std::array<const double*, 2> numeric_parameters{zero.data(), point_world.data()};
    ASSERT_TRUE(numeric.Evaluate(numeric_parameters.data(), numeric_residual.data(),
                                 numeric_jacobians.data()));

    for (int r = 0; r < kDim; ++r) {
      EXPECT_NEAR(residual[r], numeric_residual[r], 1e-12);
    }
    EXPECT_LT((j_pose.template leftCols<6>() - n_pose).norm(), 1e-6 * n_pose.norm())
        << "trial " << trial;
    EXPECT_EQ(j_pose.col(6).norm(), 0.0);
    EXPECT_LT((j_point - n_point).norm(), 1e-6 * n_point.norm()) << "trial " << trial;
  }
}

TEST(ReprojectionCost, MonoJacobiansMatchNumericDifferentiation) {
  expect_reprojection_jacobians_match<2>(false);
}

TEST(ReprojectionCost, StereoJacobiansMatchNumericDifferentiation) {
  expect_reprojection_jacobians_match<3>(true);
}

TEST(ReprojectionCost, ResidualSquaredNormIsWeightedChiSquare) {
  const ProjectionIntrinsics intrinsics(test::synthetic_camera(), test::kSyntheticBf);
  const Eigen::Vector3d point(0.3, -0.2, 2.5);
  KeypointMeasurement measurement;
  measurement.pixel = test::synthetic_camera().project(point) + Eigen::Vector2d(2.0, -1.0);
  measurement.u_right = measurement.pixel.x() - test::kSyntheticBf / point.z() + 0.5;
  measurement.inv_sigma2 = 0.25;
  measurement.weight = 2.0;
  const StereoReprojectionCost cost(intrinsics, measurement);
  const Se3Parameters pose = to_parameters(SE3());
  const std::array<const double*, 2> parameters{pose.data(), point.data()};
  Eigen::Vector3d residual;
  ASSERT_TRUE(cost.Evaluate(parameters.data(), residual.data(), nullptr));
  // Errors (-2, 1, -2.5): u_right carries the u shift plus its own 0.5.
  const double chi2 = 0.25 * (4.0 + 1.0 + 6.25);
  EXPECT_NEAR(residual.squaredNorm(), 2.0 * chi2, 1e-9);
  EXPECT_NEAR(reprojection_chi2(intrinsics, point, measurement).value(), chi2, 1e-9);
}

TEST(Se3Manifold, PlusIsLeftMultiplicationAndMinusInvertsIt) {
  std::mt19937 rng(3);
  const Se3Manifold manifold;
  for (int trial = 0; trial < 10; ++trial) {
    const SE3 x = test::perturb(SE3(), 1.0, 1.0, rng);
    Vector6d delta;
    delta.head<3>() = test::gaussian_vector(rng, 0.3);
    delta.tail<3>() = test::gaussian_vector(rng, 0.3);
    const Se3Parameters x_parameters = to_parameters(x);
    Se3Parameters y{};
    ASSERT_TRUE(manifold.Plus(x_parameters.data(), delta.data(), y.data()));
    const SE3 expected = SE3::exp(delta) * x;
    EXPECT_LT((se3_from_parameters(y.data()).matrix() - expected.matrix()).norm(), 1e-12);
    Vector6d recovered;
    ASSERT_TRUE(manifold.Minus(y.data(), x_parameters.data(), recovered.data()));
    EXPECT_LT((recovered - delta).norm(), 1e-10);
  }
}

// The residual of an edge cost at (Plus(from, d_from), Plus(to, d_to)).
struct EdgeAtDelta {
  const ceres::CostFunction* cost;
  const double* from;
  const double* to;
  bool operator()(const double* d_from, const double* d_to, double* residual) const {
    Se3Parameters from_perturbed{};
    Se3Parameters to_perturbed{};
    Se3Manifold().Plus(from, d_from, from_perturbed.data());
    Se3Manifold().Plus(to, d_to, to_perturbed.data());
    const std::array<const double*, 2> parameters{from_perturbed.data(), to_perturbed.data()};
    return cost->Evaluate(parameters.data(), residual, nullptr);
  }
};

TEST(Se3EdgeCost, JacobiansMatchNumericDifferentiationFarFromTheMeasurement) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 25; ++trial) {
    const SE3 T_world_from = test::perturb(SE3(), 2.0, 1.0, rng);
    const SE3 T_world_to = test::perturb(SE3(), 2.0, 1.0, rng);
    // A measurement well away from the current relative pose, so J_r^-1 is far from identity.
    const SE3 measured = test::perturb(T_world_from.inverse() * T_world_to, 0.5, 0.6, rng);
    Matrix6d information = Matrix6d::Identity();
    information.diagonal() << 4.0, 4.0, 9.0, 100.0, 100.0, 50.0;
    const Se3EdgeCost analytic(measured, information.cwiseSqrt());
    const Se3Parameters from = to_parameters(T_world_from);
    const Se3Parameters to = to_parameters(T_world_to);

    Vector6d residual;
    Eigen::Matrix<double, 6, kSe3AmbientSize, Eigen::RowMajor> j_from;
    Eigen::Matrix<double, 6, kSe3AmbientSize, Eigen::RowMajor> j_to;
    std::array<double*, 2> jacobians{j_from.data(), j_to.data()};
    const std::array<const double*, 2> parameters{from.data(), to.data()};
    ASSERT_TRUE(analytic.Evaluate(parameters.data(), residual.data(), jacobians.data()));
    EXPECT_GT(residual.norm(), 1.0);

    EdgeAtDelta functor{&analytic, from.data(), to.data()};
    const ceres::NumericDiffCostFunction<EdgeAtDelta, ceres::CENTRAL, 6, 6, 6> numeric(
        &functor, ceres::DO_NOT_TAKE_OWNERSHIP);
    const std::array<double, 6> zero{};
    Vector6d numeric_residual;
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> n_from;
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> n_to;
    std::array<double*, 2> numeric_jacobians{n_from.data(), n_to.data()};
    const std::array<const double*, 2> numeric_parameters{zero.data(), zero.data()};
    ASSERT_TRUE(numeric.Evaluate(numeric_parameters.data(), numeric_residual.data(),
                                 numeric_jacobians.data()));
    EXPECT_LT((residual - numeric_residual).norm(), 1e-12);
    EXPECT_LT((j_from.leftCols<6>() - n_from).norm(), 1e-6 * n_from.norm()) << "trial " << trial;
    EXPECT_LT((j_to.leftCols<6>() - n_to).norm(), 1e-6 * n_to.norm()) << "trial " << trial;
  }
}

TEST(Se3Jacobians, RightJacobianInverseLinearisesTheLogOfAProduct) {
  // log(exp(xi) exp(eps)) ~ xi + J_r(xi)^-1 eps, for small and for moderate rotations (the two
  // branches of Q's coefficients).
  std::mt19937 rng(9);
  for (const double rotation_scale : {1e-3, 1e-1, 1.0}) {
    Vector6d xi;
    xi.head<3>() = test::gaussian_vector(rng, 1.0);
    xi.tail<3>() = test::gaussian_vector(rng, rotation_scale);
    const Matrix6d analytic = se3_right_jacobian_inverse(xi);
    Matrix6d numeric;
    constexpr double kStep = 1e-6;
    for (int c = 0; c < 6; ++c) {
      Vector6d eps = Vector6d::Zero();
      eps(c) = kStep;
      numeric.col(c) =
          ((SE3::exp(xi) * SE3::exp(eps)).log() - (SE3::exp(xi) * SE3::exp(-eps)).log()) /
          (2.0 * kStep);
    }
    EXPECT_LT((analytic - numeric).norm(), 1e-6) << "rotation scale " << rotation_scale;
  }
}

}  // namespace
}  // namespace stillslam
