#pragma once
// Ceres residual of one line observation in one frame (YPL-SLAM eq 8): the distances of the
// measured segment's endpoints to the projection (eq 7) of a world line moved into the camera
// (eq 6), with analytic Jacobians. LineReprojectionCost (pose-only solve) has one parameter
// block, the frame's T_camera_world (7, Se3Manifold, lifted Jacobian as in
// reprojection_cost.hpp), with the line held fixed; LineBundleCost (bundle adjustment) adds the
// world line as a second block, [n; v] on the orthonormal manifold (line_manifold.hpp).
#include <memory>

#include <ceres/loss_function.h>
#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/features/line_extractor.hpp"
#include "stillslam/geometry/plucker_line.hpp"
#include "stillslam/optimize/line_manifold.hpp"
#include "stillslam/optimize/line_measurement.hpp"
#include "stillslam/optimize/se3_manifold.hpp"

namespace stillslam {

// What segment `index` of `features` measured, weight 1. An endpoint distance on LSD octave k
// is measured on an image reduced 2^k times (Lines' default pyramid): sigma grows with it. FLD
// segments are all on octave 0.
[[nodiscard]] LineMeasurement segment_measurement(const LineFeatures& features, std::size_t index);

// Eq 8 and its derivative: e = (x_s . l, x_e . l) / |(l1, l2)| for l = K_L n_c, and de / dn_c.
struct LineErrorWithJacobian {
  Eigen::Vector2d error;
  Eigen::Matrix<double, 2, 3> d_error_d_moment;
};
[[nodiscard]] LineErrorWithJacobian line_error(const Eigen::Matrix3d& k_line,
                                               const Eigen::Vector3d& moment_camera,
                                               const LineMeasurement& measurement);

// d n_c / d delta for T <- exp(delta) T, delta = [rho; phi]: the moment moves by
// phi x n_c + rho x v_c (the linearised eq 6), so the Jacobian is [-[v_c]x, -[n_c]x].
[[nodiscard]] Eigen::Matrix<double, 3, 6> line_moment_pose_jacobian(const PluckerLine& line_camera);

class LineReprojectionCost final : public ceres::SizedCostFunction<2, kSe3AmbientSize> {
 public:
  LineReprojectionCost(const PinholeCamera& camera, const PluckerLine& line_world,
                       const LineMeasurement& measurement);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Matrix3d k_line_;
  PluckerLine line_world_;
  LineMeasurement measurement_;
  double sqrt_information_;
};

// A line observation in bundle adjustment: pose and world line both free.
class LineBundleCost final : public ceres::SizedCostFunction<2, kSe3AmbientSize, kLineAmbientSize> {
 public:
  LineBundleCost(const PinholeCamera& camera, const LineMeasurement& measurement);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Matrix3d k_line_;
  LineMeasurement measurement_;
  double sqrt_information_;
};

// Chi-square of a line observation: inv_sigma2 |e|^2 with e of eq 8 (unweighted; not finite when
// the line projects to a point).
[[nodiscard]] double line_chi2(const PinholeCamera& camera, const SE3& T_camera_world,
                               const PluckerLine& line_world, const LineMeasurement& measurement);

// Huber (eq 10) with delta in pixels of the unweighted endpoint distance, scaled with the weight
// as make_reprojection_loss does, so lambda_l scales the cost without moving the switch point.
[[nodiscard]] std::unique_ptr<ceres::LossFunction> make_line_loss(
    const LineMeasurement& measurement, double huber_delta_px);

}  // namespace stillslam
