#include "stillslam/eval/alignment.hpp"

#include <gtest/gtest.h>

#include <random>

#include "stillslam/eval/ate.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

Eigen::Matrix3Xd random_points(int count, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> coordinate(-3.0, 3.0);
  Eigen::Matrix3Xd points(3, count);
  for (int i = 0; i < count; ++i) {
    points.col(i) =
        Eigen::Vector3d(coordinate(generator), coordinate(generator), coordinate(generator));
  }
  return points;
}

Eigen::Matrix3Xd transformed(const Sim3& transform, const Eigen::Matrix3Xd& points) {
  Eigen::Matrix3Xd result(3, points.cols());
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    result.col(i) = transform * Eigen::Vector3d(points.col(i));
  }
  return result;
}

SE3 known_rigid() {
  return SE3(so3_exp(Eigen::Vector3d(0.4, -1.1, 2.3)), Eigen::Vector3d(1.5, -2.0, 0.75));
}

TEST(AlignPositions, Se3RecoversAKnownRigidTransform) {
  const Eigen::Matrix3Xd estimate = random_points(50, 1);
  const Sim3 truth(1.0, known_rigid());
  const Sim3 aligned = align_positions(estimate, transformed(truth, estimate), Alignment::se3);
  EXPECT_EQ(aligned.scale(), 1.0);
  EXPECT_LT((aligned.matrix() - truth.matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(AlignPositions, Se3DoesNotEstimateScale) {
  const Eigen::Matrix3Xd estimate = random_points(50, 2);
  const Sim3 truth(2.0, known_rigid());
  const Sim3 aligned = align_positions(estimate, transformed(truth, estimate), Alignment::se3);
  EXPECT_EQ(aligned.scale(), 1.0);
  // The rotation is still the right one: scaling does not change the optimal rotation.
  EXPECT_LT(aligned.rotation().angularDistance(truth.rotation()), 1e-9);
}

TEST(AlignPositions, Sim3RecoversAKnownSimilarityTransform) {
  const Eigen::Matrix3Xd estimate = random_points(50, 3);
  const Sim3 truth(0.37, known_rigid());
  const Sim3 aligned = align_positions(estimate, transformed(truth, estimate), Alignment::sim3);
  EXPECT_NEAR(aligned.scale(), 0.37, 1e-9);
  EXPECT_LT((aligned.matrix() - truth.matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(AlignPositions, NeverReturnsAReflectionForMirroredPoints) {
  // Points mirrored in a plane: the best proper rotation is not a reflection (Umeyama eq. 39).
  const Eigen::Matrix3Xd estimate = random_points(30, 4);
  Eigen::Matrix3Xd mirrored = estimate;
  mirrored.row(2) *= -1.0;
  const Sim3 aligned = align_positions(estimate, mirrored, Alignment::se3);
  EXPECT_NEAR(aligned.rotation().toRotationMatrix().determinant(), 1.0, 1e-12);
}

TEST(AlignPositions, NoneIsTheIdentity) {
  const Eigen::Matrix3Xd estimate = random_points(5, 5);
  const Sim3 aligned =
      align_positions(estimate, transformed(Sim3(1.0, known_rigid()), estimate), Alignment::none);
  EXPECT_EQ(aligned.matrix(), Eigen::Matrix4d::Identity());
}

TEST(AlignPositions, RejectsMismatchedOrTooFewPoints) {
  EXPECT_THROW(align_positions(random_points(4, 6), random_points(5, 6), Alignment::se3), Error);
  EXPECT_THROW(align_positions(random_points(1, 6), random_points(1, 6), Alignment::se3), Error);
  const Eigen::Matrix3Xd coincident = Eigen::Matrix3Xd::Ones(3, 4);
  EXPECT_THROW(align_positions(coincident, random_points(4, 7), Alignment::sim3), Error);
}

TEST(ParseAlignment, AcceptsTheThreeNamesAndRejectsOthers) {
  EXPECT_EQ(parse_alignment("se3"), Alignment::se3);
  EXPECT_EQ(parse_alignment("sim3"), Alignment::sim3);
  EXPECT_EQ(parse_alignment("none"), Alignment::none);
  EXPECT_EQ(alignment_name(Alignment::sim3), "sim3");
  EXPECT_THROW(parse_alignment("SE3x"), Error);
}

}  // namespace
}  // namespace stillslam
