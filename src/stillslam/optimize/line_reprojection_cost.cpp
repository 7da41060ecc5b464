#include "stillslam/optimize/line_reprojection_cost.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "stillslam/geometry/so3.hpp"

namespace stillslam {

LineErrorWithJacobian line_error(const Eigen::Matrix3d& k_line,
                                 const Eigen::Vector3d& moment_camera,
                                 const LineMeasurement& measurement) {
  const Eigen::Vector3d l = k_line * moment_camera;
  const double norm2 = l.head<2>().squaredNorm();
  const double norm = std::sqrt(norm2);
  const Eigen::Vector3d start = measurement.start.homogeneous();
  const Eigen::Vector3d end = measurement.end.homogeneous();
  LineErrorWithJacobian result;
  result.error = Eigen::Vector2d(start.dot(l), end.dot(l)) / norm;
  // d/dl of (x . l) / |l_12| = x^T / |l_12| - (x . l) (l1, l2, 0) / |l_12|^3.
  const Eigen::Vector3d l12(l.x(), l.y(), 0.0);
  Eigen::Matrix<double, 2, 3> d_error_d_line;
  d_error_d_line.row(0) =
      start.transpose() / norm - start.dot(l) / (norm2 * norm) * l12.transpose();
  d_error_d_line.row(1) = end.transpose() / norm - end.dot(l) / (norm2 * norm) * l12.transpose();
  result.d_error_d_moment = d_error_d_line * k_line;
  return result;
}

Eigen::Matrix<double, 3, 6> line_moment_pose_jacobian(const PluckerLine& line_camera) {
  Eigen::Matrix<double, 3, 6> jacobian;
  jacobian.leftCols<3>() = -hat(line_camera.direction());
  jacobian.rightCols<3>() = -hat(line_camera.moment());
  return jacobian;
}

LineReprojectionCost::LineReprojectionCost(const PinholeCamera& camera,
                                           const PluckerLine& line_world,
                                           const LineMeasurement& measurement)
    : k_line_(line_projection_matrix(camera)),
      line_world_(line_world),
      measurement_(measurement),
      sqrt_information_(std::sqrt(measurement.weight * measurement.inv_sigma2)) {}

bool LineReprojectionCost::Evaluate(double const* const* parameters, double* residuals,
                                    double** jacobians) const {
  const PluckerLine line_camera = line_world_.transformed(se3_from_parameters(parameters[0]));
  const LineErrorWithJacobian error = line_error(k_line_, line_camera.moment(), measurement_);
  Eigen::Map<Eigen::Vector2d> residual(residuals);
  if (!error.error.allFinite()) {
    // The line projects to a point (it passes through the camera centre): no image line, no pull.
    residual.setZero();
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 2, kSe3AmbientSize, Eigen::RowMajor>>(jacobians[0])
          .setZero();
    }
    return true;
  }
  residual = sqrt_information_ * error.error;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 2, kSe3AmbientSize, Eigen::RowMajor>> j_pose(jacobians[0]);
    j_pose.leftCols<kSe3TangentSize>() =
        sqrt_information_ * error.d_error_d_moment * line_moment_pose_jacobian(line_camera);
    j_pose.col(kSe3TangentSize).setZero();
  }
  return true;
}

std::unique_ptr<ceres::LossFunction> make_line_loss(const LineMeasurement& measurement,
                                                    double huber_delta_px) {
  return std::make_unique<ceres::HuberLoss>(std::sqrt(measurement.weight * measurement.inv_sigma2) *
                                            huber_delta_px);
}

}  // namespace stillslam
