#include "stillslam/geometry/se3.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace stillslam {
namespace {

constexpr double kTight = 1e-12;

std::vector<Vector6d> tangent_samples() {
  std::mt19937 generator(42);
  std::uniform_real_distribution<double> value(-1.5, 1.5);
  std::vector<Vector6d> samples;
  for (int i = 0; i < 50; ++i) {
    Vector6d xi;
    for (int k = 0; k < 6; ++k) {
      xi(k) = value(generator);
    }
    samples.push_back(xi);
  }
  // Small and tiny rotations exercise the Taylor branches.
  Vector6d small;
  small << 0.3, -0.2, 0.1, 1e-6, -2e-6, 3e-7;
  samples.push_back(small);
  Vector6d tiny;
  tiny << 1.0, 2.0, 3.0, 1e-12, 0.0, -1e-12;
  samples.push_back(tiny);
  samples.push_back(Vector6d::Zero());
  return samples;
}

TEST(SE3, ExpThenLogIsTheIdentityOnTangentVectors) {
  for (const auto& xi : tangent_samples()) {
    EXPECT_LT((SE3::exp(xi).log() - xi).norm(), 1e-10) << xi.transpose();
  }
}

TEST(SE3, LogThenExpIsTheIdentityOnTransforms) {
  for (const auto& xi : tangent_samples()) {
    const SE3 pose = SE3::exp(xi);
    EXPECT_LT((SE3::exp(pose.log()).matrix() - pose.matrix()).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(SE3, ExpOfPureTranslationAndPureRotation) {
  Vector6d translation = Vector6d::Zero();
  translation.head<3>() = Eigen::Vector3d(1.0, -2.0, 0.5);
  EXPECT_LT((SE3::exp(translation).translation() - Eigen::Vector3d(1.0, -2.0, 0.5)).norm(), kTight);
  EXPECT_LT(SE3::exp(translation).rotation_angle(), kTight);

  Vector6d rotation = Vector6d::Zero();
  rotation(5) = M_PI / 2;
  const SE3 quarter_turn = SE3::exp(rotation);
  EXPECT_LT((quarter_turn * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), kTight);
  EXPECT_NEAR(quarter_turn.rotation_angle(), M_PI / 2, kTight);
}

TEST(SE3, RotationAngleNearPiStaysInRange) {
  const SE3 almost_half_turn(so3_exp(Eigen::Vector3d(0.0, M_PI - 1e-9, 0.0)),
                             Eigen::Vector3d::Zero());
  EXPECT_NEAR(almost_half_turn.rotation_angle(), M_PI - 1e-9, 1e-8);
  const SE3 half_turn(so3_exp(Eigen::Vector3d(0.0, 0.0, M_PI)), Eigen::Vector3d::Zero());
  EXPECT_NEAR(half_turn.rotation_angle(), M_PI, 1e-12);
}

TEST(SE3, CompositionMatchesMatrixProductAndActsOnPoints) {
  const auto samples = tangent_samples();
  const Eigen::Vector3d point(0.3, -1.2, 4.0);
  for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
    const SE3 a = SE3::exp(samples[i]);
    const SE3 b = SE3::exp(samples[i + 1]);
    EXPECT_LT(((a * b).matrix() - a.matrix() * b.matrix()).cwiseAbs().maxCoeff(), kTight);
    EXPECT_LT(((a * b) * point - a * (b * point)).norm(), 1e-11);
  }
}

TEST(SE3, CompositionIsAssociative) {
  const auto samples = tangent_samples();
  const SE3 a = SE3::exp(samples[0]);
  const SE3 b = SE3::exp(samples[1]);
  const SE3 c = SE3::exp(samples[2]);
  EXPECT_LT((((a * b) * c).matrix() - (a * (b * c)).matrix()).cwiseAbs().maxCoeff(), kTight);
}

TEST(SE3, InverseUndoesTheTransform) {
  for (const auto& xi : tangent_samples()) {
    const SE3 pose = SE3::exp(xi);
    EXPECT_LT(
        ((pose * pose.inverse()).matrix() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(),
        kTight);
    EXPECT_LT((pose.inverse().matrix() - pose.matrix().inverse()).cwiseAbs().maxCoeff(), 1e-11);
  }
}

TEST(SE3, FromMatrixRecoversTheTransformAndReorthonormalises) {
  const SE3 pose = SE3::exp(tangent_samples()[3]);
  EXPECT_LT((SE3::from_matrix(pose.matrix()).matrix() - pose.matrix()).cwiseAbs().maxCoeff(),
            kTight);
  Eigen::Matrix4d noisy = pose.matrix();
  noisy.topLeftCorner<3, 3>() *= 1.001;  // a slightly scaled rotation block
  const SE3 projected = SE3::from_matrix(noisy);
  EXPECT_LT((projected.rotation_matrix() - pose.rotation_matrix()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(projected.translation(), pose.translation());
}

TEST(Sim3, CompositionInverseAndActionAgreeWithMatrices) {
  const auto samples = tangent_samples();
  const Sim3 a(2.5, SE3::exp(samples[4]));
  const Sim3 b(0.3, SE3::exp(samples[5]));
  EXPECT_LT(((a * b).matrix() - a.matrix() * b.matrix()).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_NEAR((a * b).scale(), 0.75, kTight);
  EXPECT_LT(((a * a.inverse()).matrix() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(),
            1e-11);
  const Eigen::Vector3d point(1.0, 2.0, -3.0);
  const Eigen::Vector4d homogeneous = a.matrix() * point.homogeneous();
  EXPECT_LT((a * point - homogeneous.head<3>()).norm(), 1e-11);
}

}  // namespace
}  // namespace stillslam
