#pragma once
// 3-D lines for point-line SLAM (YPL-SLAM, paper 001, section 3.5): Plücker coordinates
// (eq 5), their rigid transform (eq 6), projection to an image line (eq 7), the endpoint
// distances of the line error (eq 8), and the orthonormal representation (U, W) with its
// 4-dof update, the minimal parameterisation an optimiser steps on (Bartoli & Sturm, "Structure
// from motion using lines", CVIU 2005).
//
// Convention: L = [n; v] with v = P2 - P1 the direction and n = P1 x P2 = P1 x v the moment (the
// normal of the plane through the origin and the line, |n| / |v| its distance from the origin).
// Eq 5 writes v = w1 P1 - w2 P2, the opposite sign for w1 = w2 = 1; the sign of a homogeneous
// line is immaterial. Plücker constraint: n . v = 0.
#include <Eigen/Core>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"

namespace stillslam {

using Vector4d = Eigen::Matrix<double, 4, 1>;

class PluckerLine {
 public:
  PluckerLine() = default;
  PluckerLine(const Eigen::Vector3d& moment, const Eigen::Vector3d& direction)
      : moment_(moment), direction_(direction) {}

  // Eq 5 with w1 = w2 = 1: the line through p1 and p2 (p1 != p2).
  static PluckerLine through(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2);

  [[nodiscard]] const Eigen::Vector3d& moment() const { return moment_; }        // n
  [[nodiscard]] const Eigen::Vector3d& direction() const { return direction_; }  // v
  [[nodiscard]] Vector6d vector() const;                                         // [n; v]

  // Eq 6: the same line in frame a when this one is in frame b (T_a_b maps b to a).
  [[nodiscard]] PluckerLine transformed(const SE3& T_a_b) const;

  // The point of the line closest to the origin, (v x n) / |v|^2.
  [[nodiscard]] Eigen::Vector3d closest_point_to_origin() const;
  // Distance from a point to the line.
  [[nodiscard]] double distance_to(const Eigen::Vector3d& point) const;
  // Plücker constraint residual n . v / (|n| |v|) (0 for a valid line).
  [[nodiscard]] double constraint_residual() const;

 private:
  Eigen::Vector3d moment_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_ = Eigen::Vector3d::UnitX();
};

// Eq 6's 6x6 matrix [[R, [t]x R], [0, R]] acting on [n; v] (the SE(3) adjoint).
[[nodiscard]] Matrix6d line_transform_matrix(const SE3& T_a_b);

// Eq 7's K_L with l = K_L n_c: the cofactor matrix of K, det(K) K^-T =
// [[fy, 0, 0], [0, fx, 0], [-fy cx, -fx cy, fx fy]]. (The paper prints fx, fy swapped on the
// diagonal and -fx cx; those would not map n_c to the image line unless fx = fy, which the
// projection test checks against projecting two points.)
[[nodiscard]] Eigen::Matrix3d line_projection_matrix(const PinholeCamera& camera);

// Eq 7: the homogeneous image line (undistorted pixels) of a line in the camera frame.
[[nodiscard]] Eigen::Vector3d project_line(const PinholeCamera& camera,
                                           const PluckerLine& line_camera);

// Eq 8: signed distances (pixels) of a measured segment's endpoints to the image line l.
[[nodiscard]] Eigen::Vector2d endpoint_line_distances(const Eigen::Vector3d& image_line,
                                                      const Eigen::Vector2d& start,
                                                      const Eigen::Vector2d& end);

// Orthonormal representation: [n v] = U diag(w1, w2) (first two columns), U in SO(3),
// W = [[w1, -w2], [w2, w1]] in SO(2) with (w1, w2) = (|n|, |v|) / |(n, v)|. Four degrees of
// freedom: three in U, one in W. The Plücker constraint holds by construction for any (U, W).
class OrthonormalLine {
 public:
  OrthonormalLine() = default;
  OrthonormalLine(const Eigen::Matrix3d& u, const Eigen::Matrix2d& w) : u_(u), w_(w) {}

  // For a line through the origin (n = 0) the first column of U is any unit vector normal to v.
  static OrthonormalLine from_plucker(const PluckerLine& line);
  // The line with |v| = 1 (so |n| is its distance from the origin).
  [[nodiscard]] PluckerLine to_plucker() const;

  // The 4-dof update U <- U exp([theta]x), W <- W R(phi) for delta = (theta, phi).
  [[nodiscard]] OrthonormalLine plus(const Vector4d& delta) const;
  // The step delta with this->plus(delta) == other (for lines near each other).
  [[nodiscard]] Vector4d minus(const OrthonormalLine& other) const;
  // d to_plucker(plus(delta)) / d delta at delta = 0, 6 x 4 over [n; v]: with u_i the columns
  // of U and (w1, w2) the first column of W, d n = (w1 / w2) [0, -u3, u2] dtheta - u1 / w2^2 dphi
  // and d v = [u3, 0, -u1] dtheta.
  [[nodiscard]] Eigen::Matrix<double, 6, 4> plucker_jacobian() const;

  [[nodiscard]] const Eigen::Matrix3d& u() const { return u_; }
  [[nodiscard]] const Eigen::Matrix2d& w() const { return w_; }

 private:
  Eigen::Matrix3d u_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix2d w_ = Eigen::Matrix2d::Identity();
};

// A 3-D line segment: the endpoints kept for display, culling and overlap tests; the infinite
// line is what the optimiser constrains.
struct LineSegment3d {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d end = Eigen::Vector3d::UnitX();

  [[nodiscard]] PluckerLine line() const { return PluckerLine::through(start, end); }
  [[nodiscard]] double length() const { return (end - start).norm(); }
  // The segment moved onto `line`: each endpoint replaced by its closest point on the line (after
  // an optimiser moved the infinite line, the endpoints follow it).
  [[nodiscard]] LineSegment3d projected_onto(const PluckerLine& line) const;
};

}  // namespace stillslam
