// Plücker lines (YPL-SLAM eqs 5-8) against brute force: transform with eq 6 and project with
// eq 7, and compare with the image line through the projections of two 3-D points of the line;
// the orthonormal representation round-trips and its 4-dof update keeps n . v = 0.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/SVD>

#include "stillslam/geometry/plucker_line.hpp"

namespace stillslam {
namespace {

constexpr double kTolerance = 1e-9;

// A deliberately non-square camera (fx != fy, cx, cy off-centre) so that eq 7's matrix is
// tested in full.
PinholeCamera test_camera() {
  return PinholeCamera(525.0, 490.0, 310.0, 255.0, 640, 480);
}

SE3 random_pose(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Vector3d rotation_vector(0.4 * normal(rng), 0.4 * normal(rng), 0.4 * normal(rng));
  return SE3(so3_exp(rotation_vector), Eigen::Vector3d(normal(rng), normal(rng), normal(rng)));
}

Eigen::Vector3d random_point(std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return {normal(rng), normal(rng), normal(rng)};
}

TEST(PluckerLine, ThroughTwoPointsSatisfiesTheConstraintAndContainsThem) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d p1 = random_point(rng);
    const Eigen::Vector3d p2 = random_point(rng);
    const PluckerLine line = PluckerLine::through(p1, p2);
    EXPECT_NEAR(line.constraint_residual(), 0.0, kTolerance);
    EXPECT_NEAR(line.distance_to(p1), 0.0, kTolerance);
    EXPECT_NEAR(line.distance_to(p2), 0.0, kTolerance);
    EXPECT_NEAR(line.distance_to(0.3 * p1 + 0.7 * p2), 0.0, kTolerance);
    const Eigen::Vector3d closest = line.closest_point_to_origin();
    EXPECT_NEAR(closest.dot(line.direction()), 0.0, kTolerance);
    EXPECT_NEAR(line.distance_to(closest), 0.0, kTolerance);
    EXPECT_NEAR(closest.norm(), line.moment().norm() / line.direction().norm(), kTolerance);
  }
}

TEST(PluckerLine, TransformMatchesTransformingTwoPointsAndTheSixBySixMatrix) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d p1 = random_point(rng);
    const Eigen::Vector3d p2 = random_point(rng);
    const SE3 T_c_w = random_pose(rng);
    const PluckerLine expected = PluckerLine::through(T_c_w * p1, T_c_w * p2);
    const PluckerLine transformed = PluckerLine::through(p1, p2).transformed(T_c_w);
    EXPECT_TRUE(transformed.vector().isApprox(expected.vector(), kTolerance))
        << transformed.vector().transpose() << " vs " << expected.vector().transpose();
    const Vector6d by_matrix = line_transform_matrix(T_c_w) * PluckerLine::through(p1, p2).vector();
    EXPECT_TRUE(by_matrix.isApprox(expected.vector(), kTolerance));
  }
}

TEST(PluckerLine, ProjectionIsTheImageLineThroughTheProjectedPoints) {
  const PinholeCamera camera = test_camera();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> depth(1.0, 5.0);
  std::uniform_real_distribution<double> lateral(-1.5, 1.5);
  int tested = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const SE3 T_c_w = random_pose(rng);
    const SE3 T_w_c = T_c_w.inverse();
    // Two points in front of the camera, given in the world frame.
    const Eigen::Vector3d p1_w = T_w_c * Eigen::Vector3d(lateral(rng), lateral(rng), depth(rng));
    const Eigen::Vector3d p2_w = T_w_c * Eigen::Vector3d(lateral(rng), lateral(rng), depth(rng));
    const Eigen::Vector2d u1 = camera.project(T_c_w * p1_w);
    const Eigen::Vector2d u2 = camera.project(T_c_w * p2_w);
    if ((u1 - u2).norm() < 5.0) {
      continue;
    }
    const Eigen::Vector3d brute_force = u1.homogeneous().cross(u2.homogeneous());
    const Eigen::Vector3d projected =
        project_line(camera, PluckerLine::through(p1_w, p2_w).transformed(T_c_w));
    // Same homogeneous line: parallel 3-vectors.
    EXPECT_NEAR(projected.normalized().cross(brute_force.normalized()).norm(), 0.0, 1e-9);
    // Eq 8 on the projected points themselves: zero distance; on a shifted copy, the shift.
    const Eigen::Vector2d zero = endpoint_line_distances(projected, u1, u2);
    EXPECT_NEAR(zero.norm(), 0.0, 1e-6);
    const Eigen::Vector2d normal = projected.head<2>().normalized();
    const Eigen::Vector2d shifted =
        endpoint_line_distances(projected, u1 + 3.0 * normal, u2 - 2.0 * normal);
    EXPECT_NEAR(shifted.x(), 3.0, 1e-6);
    EXPECT_NEAR(shifted.y(), -2.0, 1e-6);
    ++tested;
  }
  EXPECT_GT(tested, 80);
}

TEST(PluckerLine, ThePrintedEquation7MatrixIsWrongForNonSquarePixels) {
  // The paper's K = [[fx, 0, 0], [0, fy, 0], [-fx cx, -fx cy, fx fy]] versus ours, on one line:
  // only ours gives the brute-force image line when fx != fy.
  const PinholeCamera camera = test_camera();
  const Eigen::Vector3d p1(-0.5, 0.2, 2.0);
  const Eigen::Vector3d p2(0.7, -0.4, 3.0);
  const Eigen::Vector2d u1 = camera.project(p1);
  const Eigen::Vector2d u2 = camera.project(p2);
  Eigen::Matrix3d printed;
  printed << camera.fx(), 0, 0, 0, camera.fy(), 0, -camera.fx() * camera.cx(),
      -camera.fx() * camera.cy(), camera.fx() * camera.fy();
  const Eigen::Vector3d n = PluckerLine::through(p1, p2).moment();
  // Distances (pixels) of the two projected points to each candidate image line.
  EXPECT_GT(endpoint_line_distances(printed * n, u1, u2).cwiseAbs().maxCoeff(), 5.0);
  EXPECT_LT(
      endpoint_line_distances(line_projection_matrix(camera) * n, u1, u2).cwiseAbs().maxCoeff(),
      1e-9);
}

TEST(OrthonormalLine, RoundTripsThePluckerLine) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    const PluckerLine line = PluckerLine::through(random_point(rng), random_point(rng));
    const OrthonormalLine orthonormal = OrthonormalLine::from_plucker(line);
    EXPECT_TRUE((orthonormal.u().transpose() * orthonormal.u()).isIdentity(kTolerance));
    EXPECT_NEAR(orthonormal.u().determinant(), 1.0, kTolerance);
    EXPECT_TRUE((orthonormal.w().transpose() * orthonormal.w()).isIdentity(kTolerance));
    const PluckerLine back = orthonormal.to_plucker();
    // Same line up to scale: |v| = 1 after the round trip.
    const double scale = line.direction().norm();
    EXPECT_TRUE(back.direction().isApprox(line.direction() / scale, kTolerance));
    EXPECT_TRUE(back.moment().isApprox(line.moment() / scale, kTolerance));
  }
}

TEST(OrthonormalLine, UpdateKeepsThePluckerConstraintAndAZeroStepChangesNothing) {
  std::mt19937 rng(5);
  std::normal_distribution<double> step(0.0, 0.3);
  for (int trial = 0; trial < 50; ++trial) {
    OrthonormalLine line =
        OrthonormalLine::from_plucker(PluckerLine::through(random_point(rng), random_point(rng)));
    for (int update = 0; update < 20; ++update) {
      const Vector4d delta(step(rng), step(rng), step(rng), step(rng));
      line = line.plus(delta);
      const PluckerLine after = line.to_plucker();
      EXPECT_NEAR(after.moment().dot(after.direction()), 0.0, 1e-9 * (1.0 + after.moment().norm()));
      EXPECT_TRUE((line.u().transpose() * line.u()).isIdentity(1e-9));
      EXPECT_NEAR(line.w().determinant(), 1.0, 1e-9);
      const PluckerLine same = line.plus(Vector4d::Zero()).to_plucker();
      EXPECT_TRUE(same.vector().isApprox(after.vector(), 1e-12));
    }
  }
}

TEST(OrthonormalLine, TheUpdateIsMinimalAndItsJacobianIsTheClosedForm) {
  // d(Plücker line, |v| = 1) / d(delta) at delta = 0 has rank 4: no update direction is wasted
  // and the four span the line's degrees of freedom.
  std::mt19937 rng(6);
  for (int trial = 0; trial < 20; ++trial) {
    const OrthonormalLine line =
        OrthonormalLine::from_plucker(PluckerLine::through(random_point(rng), random_point(rng)));
    Eigen::Matrix<double, 6, 4> jacobian;
    constexpr double kStep = 1e-6;
    for (int k = 0; k < 4; ++k) {
      const Vector4d delta = kStep * Vector4d::Unit(k);
      jacobian.col(k) =
          (line.plus(delta).to_plucker().vector() - line.plus(-delta).to_plucker().vector()) /
          (2.0 * kStep);
    }
    const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 4>> svd(jacobian);
    EXPECT_GT(svd.singularValues()(3), 1e-3 * svd.singularValues()(0));
    // The closed form the line manifold gives Ceres is this derivative.
    EXPECT_LT((line.plucker_jacobian() - jacobian).norm(), 1e-6 * (1.0 + jacobian.norm()));
    // minus undoes a small plus.
    const Vector4d step(0.03, -0.02, 0.05, -0.04);
    EXPECT_LT((line.minus(line.plus(step)) - step).norm(), 1e-9);
  }
}

TEST(OrthonormalLine, LineThroughTheOriginHasAValidRepresentation) {
  const PluckerLine line = PluckerLine::through(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 2, 3));
  const OrthonormalLine orthonormal = OrthonormalLine::from_plucker(line);
  EXPECT_TRUE((orthonormal.u().transpose() * orthonormal.u()).isIdentity(kTolerance));
  const PluckerLine back = orthonormal.to_plucker();
  EXPECT_NEAR(back.moment().norm(), 0.0, kTolerance);
  EXPECT_TRUE(back.direction().isApprox(Eigen::Vector3d(1, 2, 3).normalized(), kTolerance));
}

TEST(LineSegment3d, ProjectedOntoAMovedLineKeepsItsEndpointsClosestToTheOldOnes) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    const LineSegment3d segment{random_point(rng), random_point(rng)};
    const PluckerLine moved = PluckerLine::through(random_point(rng), random_point(rng));
    const LineSegment3d refitted = segment.projected_onto(moved);
    EXPECT_NEAR(moved.distance_to(refitted.start), 0.0, kTolerance);
    EXPECT_NEAR(moved.distance_to(refitted.end), 0.0, kTolerance);
    // Closest: the offset from the old endpoint is perpendicular to the line.
    const Eigen::Vector3d direction = moved.direction().normalized();
    EXPECT_NEAR((segment.start - refitted.start).dot(direction), 0.0, kTolerance);
    EXPECT_NEAR((segment.end - refitted.end).dot(direction), 0.0, kTolerance);
  }
  // Onto its own line the segment stays where it is.
  const LineSegment3d segment{random_point(rng), random_point(rng)};
  const LineSegment3d same = segment.projected_onto(segment.line());
  EXPECT_TRUE(same.start.isApprox(segment.start, kTolerance));
  EXPECT_TRUE(same.end.isApprox(segment.end, kTolerance));
}

}  // namespace
}  // namespace stillslam
