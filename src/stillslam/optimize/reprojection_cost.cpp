#include "stillslam/optimize/reprojection_cost.hpp"

#include <cmath>

#include <Eigen/Core>

namespace stillslam {

template <int kDim>
ReprojectionCost<kDim>::ReprojectionCost(const ProjectionIntrinsics& intrinsics,
                                         const KeypointMeasurement& measurement)
    : intrinsics_(intrinsics),
      measured_(measured_vector<kDim>(measurement)),
      sqrt_information_(std::sqrt(measurement.weight * measurement.inv_sigma2)) {}

template <int kDim>
bool ReprojectionCost<kDim>::Evaluate(double const* const* parameters, double* residuals,
                                      double** jacobians) const {
  const SE3 T_camera_world = se3_from_parameters(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> point_world(parameters[1]);
  const Eigen::Vector3d point_camera = T_camera_world * point_world;
  Eigen::Map<ErrorVector<kDim>> residual(residuals);
  if (point_camera.z() <= kMinPositiveDepth) {
    // Behind the camera the projection is meaningless; a zero residual with zero Jacobians keeps
    // the solver from being pulled by it. The outlier pass afterwards drops the observation.
    residual.setZero();
    for (int block = 0; block < 2 && jacobians != nullptr; ++block) {
      if (jacobians[block] != nullptr) {
        const int columns = block == 0 ? kSe3AmbientSize : 3;
        Eigen::Map<Eigen::VectorXd>(jacobians[block], kDim * columns).setZero();
      }
    }
    return true;
  }
  residual = sqrt_information_ * (project_point<kDim>(intrinsics_, point_camera) - measured_);
  if (jacobians == nullptr) {
    return true;
  }
  const Eigen::Matrix<double, kDim, 3> d_projection =
      sqrt_information_ * projection_jacobian<kDim>(intrinsics_, point_camera);
  if (jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, kDim, kSe3AmbientSize, Eigen::RowMajor>> j_pose(jacobians[0]);
    j_pose.template leftCols<kSe3TangentSize>() =
        d_projection * camera_point_pose_jacobian(point_camera);
    j_pose.col(kSe3TangentSize).setZero();
  }
  if (jacobians[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, kDim, 3, Eigen::RowMajor>> j_point(jacobians[1]);
    j_point = d_projection * T_camera_world.rotation_matrix();
  }
  return true;
}

template class ReprojectionCost<2>;
template class ReprojectionCost<3>;

std::unique_ptr<ceres::CostFunction> make_reprojection_cost(
    const ProjectionIntrinsics& intrinsics, const KeypointMeasurement& measurement) {
  if (measurement.is_stereo()) {
    return std::make_unique<StereoReprojectionCost>(intrinsics, measurement);
  }
  return std::make_unique<MonoReprojectionCost>(intrinsics, measurement);
}

std::unique_ptr<ceres::LossFunction> make_reprojection_loss(const KeypointMeasurement& measurement,
                                                            double chi2_threshold) {
  return std::make_unique<ceres::HuberLoss>(std::sqrt(measurement.weight * chi2_threshold));
}

}  // namespace stillslam
