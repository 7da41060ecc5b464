#include "stillslam/geometry/plucker_line.hpp"

#include <cmath>

#include "stillslam/geometry/so3.hpp"

namespace stillslam {

PluckerLine PluckerLine::through(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2) {
  return {p1.cross(p2), p2 - p1};
}

Vector6d PluckerLine::vector() const {
  Vector6d result;
  result << moment_, direction_;
  return result;
}

PluckerLine PluckerLine::transformed(const SE3& T_a_b) const {
  // Eq 6, written out: n_a = R n_b + [t]x R v_b, v_a = R v_b.
  const Eigen::Vector3d rotated_direction = T_a_b.rotation() * direction_;
  return {T_a_b.rotation() * moment_ + T_a_b.translation().cross(rotated_direction),
          rotated_direction};
}

Eigen::Vector3d PluckerLine::closest_point_to_origin() const {
  return direction_.cross(moment_) / direction_.squaredNorm();
}

double PluckerLine::distance_to(const Eigen::Vector3d& point) const {
  // The moment about `point` is n - point x v; its norm over |v| is the distance.
  return (moment_ - point.cross(direction_)).norm() / direction_.norm();
}

double PluckerLine::constraint_residual() const {
  const double scale = moment_.norm() * direction_.norm();
  return scale > 0.0 ? moment_.dot(direction_) / scale : 0.0;
}

Matrix6d line_transform_matrix(const SE3& T_a_b) {
  return se3_adjoint(T_a_b);
}

Eigen::Matrix3d line_projection_matrix(const PinholeCamera& camera) {
  const double fx = camera.fx();
  const double fy = camera.fy();
  Eigen::Matrix3d k_line;
  k_line << fy, 0.0, 0.0,  //
      0.0, fx, 0.0,        //
      -fy * camera.cx(), -fx * camera.cy(), fx * fy;
  return k_line;
}

Eigen::Vector3d project_line(const PinholeCamera& camera, const PluckerLine& line_camera) {
  return line_projection_matrix(camera) * line_camera.moment();
}

Eigen::Vector2d endpoint_line_distances(const Eigen::Vector3d& image_line,
                                        const Eigen::Vector2d& start, const Eigen::Vector2d& end) {
  const double norm = image_line.head<2>().norm();
  return Eigen::Vector2d(image_line.dot(start.homogeneous()), image_line.dot(end.homogeneous())) /
         norm;
}

OrthonormalLine OrthonormalLine::from_plucker(const PluckerLine& line) {
  const Eigen::Vector3d& n = line.moment();
  const Eigen::Vector3d& v = line.direction();
  const double n_norm = n.norm();
  const double v_norm = v.norm();
  const Eigen::Vector3d u2 = v / v_norm;
  Eigen::Vector3d u1;
  // Relative to the line's own scale: n is ~1e-12 |v| for a line through the origin.
  if (n_norm > 1e-12 * v_norm) {
    u1 = n / n_norm;
  } else {
    // Any unit normal of v: cross with the axis least aligned with it.
    Eigen::Index axis = 0;
    u2.cwiseAbs().minCoeff(&axis);
    u1 = u2.cross(Eigen::Vector3d::Unit(axis)).normalized();
  }
  Eigen::Matrix3d u;
  u << u1, u2, u1.cross(u2);
  const double scale = std::hypot(n_norm, v_norm);
  const double w1 = n_norm / scale;
  const double w2 = v_norm / scale;
  Eigen::Matrix2d w;
  w << w1, -w2, w2, w1;
  return {u, w};
}

PluckerLine OrthonormalLine::to_plucker() const {
  const double w1 = w_(0, 0);
  const double w2 = w_(1, 0);
  return {(w1 / w2) * u_.col(0), u_.col(1)};
}

OrthonormalLine OrthonormalLine::plus(const Vector4d& delta) const {
  const Eigen::Matrix3d rotation = so3_exp(delta.head<3>()).toRotationMatrix();
  const double c = std::cos(delta(3));
  const double s = std::sin(delta(3));
  Eigen::Matrix2d planar;
  planar << c, -s, s, c;
  return {u_ * rotation, w_ * planar};
}

Vector4d OrthonormalLine::minus(const OrthonormalLine& other) const {
  Vector4d delta;
  delta.head<3>() = so3_log(Eigen::Quaterniond(u_.transpose() * other.u_));
  const Eigen::Matrix2d planar = w_.transpose() * other.w_;
  delta(3) = std::atan2(planar(1, 0), planar(0, 0));
  return delta;
}

Eigen::Matrix<double, 6, 4> OrthonormalLine::plucker_jacobian() const {
  // to_plucker: n = (w1 / w2) u1, v = u2. U exp([theta]x) moves u_i by U (theta x e_i), and
  // W R(phi) turns the angle of (w1, w2), so d(w1 / w2) / dphi = -1 / w2^2.
  const double w1 = w_(0, 0);
  const double w2 = w_(1, 0);
  const Eigen::Vector3d u1 = u_.col(0);
  const Eigen::Vector3d u2 = u_.col(1);
  const Eigen::Vector3d u3 = u_.col(2);
  Eigen::Matrix<double, 6, 4> jacobian = Eigen::Matrix<double, 6, 4>::Zero();
  jacobian.block<3, 1>(0, 1) = -(w1 / w2) * u3;
  jacobian.block<3, 1>(0, 2) = (w1 / w2) * u2;
  jacobian.block<3, 1>(0, 3) = -u1 / (w2 * w2);
  jacobian.block<3, 1>(3, 0) = u3;
  jacobian.block<3, 1>(3, 2) = -u1;
  return jacobian;
}

LineSegment3d LineSegment3d::projected_onto(const PluckerLine& line) const {
  const Eigen::Vector3d direction = line.direction().normalized();
  const Eigen::Vector3d base = line.closest_point_to_origin();
  const auto onto = [&](const Eigen::Vector3d& point) {
    return Eigen::Vector3d(base + direction.dot(point - base) * direction);
  };
  return {onto(start), onto(end)};
}

}  // namespace stillslam
