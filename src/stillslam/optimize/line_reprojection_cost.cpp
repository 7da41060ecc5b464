#include "stillslam/optimize/line_reprojection_cost.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "stillslam/geometry/so3.hpp"

namespace stillslam {

LineMeasurement segment_measurement(const LineFeatures& features, std::size_t index) {
  LineMeasurement measurement;
  measurement.start = features.segments[index].start;
  measurement.end = features.segments[index].end;
  const double scale = std::pow(2.0, features.keylines[index].octave);
  measurement.inv_sigma2 = 1.0 / (scale * scale);
  return measurement;
}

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

namespace {

// The residual and, when asked, its Jacobians for the pose (lifted, see se3_manifold.hpp) and
// the world line [n; v] (d n_c / d n_w = R, d n_c / d v_w = [t]x R by eq 6); either may be null.
// Shared by the pose-only and the bundle-adjustment cost.
void evaluate_line_residual(const Eigen::Matrix3d& k_line, const LineMeasurement& measurement,
                            double sqrt_information, const SE3& T_camera_world,
                            const PluckerLine& line_world, double* residuals, double* j_pose_out,
                            double* j_line_out) {
  using PoseJacobian = Eigen::Matrix<double, 2, kSe3AmbientSize, Eigen::RowMajor>;
  using LineJacobian = Eigen::Matrix<double, 2, kLineAmbientSize, Eigen::RowMajor>;
  const PluckerLine line_camera = line_world.transformed(T_camera_world);
  const LineErrorWithJacobian error = line_error(k_line, line_camera.moment(), measurement);
  Eigen::Map<Eigen::Vector2d> residual(residuals);
  if (!error.error.allFinite()) {
    // The line projects to a point (it passes through the camera centre): no image line, no pull.
    residual.setZero();
    if (j_pose_out != nullptr) {
      Eigen::Map<PoseJacobian>(j_pose_out).setZero();
    }
    if (j_line_out != nullptr) {
      Eigen::Map<LineJacobian>(j_line_out).setZero();
    }
    return;
  }
  residual = sqrt_information * error.error;
  const Eigen::Matrix<double, 2, 3> d_moment = sqrt_information * error.d_error_d_moment;
  if (j_pose_out != nullptr) {
    Eigen::Map<PoseJacobian> j_pose(j_pose_out);
    j_pose.leftCols<kSe3TangentSize>() = d_moment * line_moment_pose_jacobian(line_camera);
    j_pose.col(kSe3TangentSize).setZero();
  }
  if (j_line_out != nullptr) {
    const Eigen::Matrix3d rotation = T_camera_world.rotation_matrix();
    Eigen::Map<LineJacobian> j_line(j_line_out);
    j_line.leftCols<3>() = d_moment * rotation;
    j_line.rightCols<3>() = d_moment * hat(T_camera_world.translation()) * rotation;
  }
}

double* jacobian_block(double** jacobians, int block) {
  return jacobians == nullptr ? nullptr : jacobians[block];
}

}  // namespace

bool LineReprojectionCost::Evaluate(double const* const* parameters, double* residuals,
                                    double** jacobians) const {
  evaluate_line_residual(k_line_, measurement_, sqrt_information_,
                         se3_from_parameters(parameters[0]), line_world_, residuals,
                         jacobian_block(jacobians, 0), nullptr);
  return true;
}

LineBundleCost::LineBundleCost(const PinholeCamera& camera, const LineMeasurement& measurement)
    : k_line_(line_projection_matrix(camera)),
      measurement_(measurement),
      sqrt_information_(std::sqrt(measurement.weight * measurement.inv_sigma2)) {}

bool LineBundleCost::Evaluate(double const* const* parameters, double* residuals,
                              double** jacobians) const {
  evaluate_line_residual(k_line_, measurement_, sqrt_information_,
                         se3_from_parameters(parameters[0]), line_from_parameters(parameters[1]),
                         residuals, jacobian_block(jacobians, 0), jacobian_block(jacobians, 1));
  return true;
}

double line_chi2(const PinholeCamera& camera, const SE3& T_camera_world,
                 const PluckerLine& line_world, const LineMeasurement& measurement) {
  const Eigen::Vector3d image_line = project_line(camera, line_world.transformed(T_camera_world));
  const Eigen::Vector2d error =
      endpoint_line_distances(image_line, measurement.start, measurement.end);
  return measurement.inv_sigma2 * error.squaredNorm();
}

std::unique_ptr<ceres::LossFunction> make_line_loss(const LineMeasurement& measurement,
                                                    double huber_delta_px) {
  return std::make_unique<ceres::HuberLoss>(std::sqrt(measurement.weight * measurement.inv_sigma2) *
                                            huber_delta_px);
}

}  // namespace stillslam
