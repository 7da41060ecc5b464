#include "stillslam/enhance/streak_velocity.hpp"

#include <Eigen/Dense>
#include <algorithm>

namespace stillslam {

ImageMotion image_motion(const PinholeCamera& camera, const Eigen::Vector2d& pixel, double depth,
                         const Vector6d& velocity) {
  const Eigen::Vector3d point = camera.unproject(pixel, depth);
  // d/dt of the projection of P(t) = exp(t xi) P at t = 0: P' = v + w x P.
  const double z = point.z();
  Eigen::Matrix<double, 2, 3> by_point;
  by_point << camera.fx() / z, 0.0, -camera.fx() * point.x() / (z * z), 0.0, camera.fy() / z,
      -camera.fy() * point.y() / (z * z);
  Eigen::Matrix3d minus_skew;  // w x P = -[P]x w
  minus_skew << 0.0, point.z(), -point.y(), -point.z(), 0.0, point.x(), point.y(), -point.x(), 0.0;
  ImageMotion motion;
  motion.by_rotation = by_point * minus_skew;
  const Eigen::Vector3d point_rate = velocity.head<3>() + velocity.tail<3>().cross(point);
  motion.rate = by_point * point_rate;
  return motion;
}

std::optional<Vector6d> refine_velocity_from_streaks(const PinholeCamera& camera,
                                                     const std::vector<StreakObservation>& streaks,
                                                     const Vector6d& predicted, double exposure_s,
                                                     const StreakVelocitySettings& settings) {
  struct Row {
    Eigen::Vector2d target;  // the streak's extent minus what the predicted translation draws
    Eigen::Matrix<double, 2, 3> by_rotation;
  };
  std::vector<Row> rows;
  rows.reserve(streaks.size());
  for (const StreakObservation& streak : streaks) {
    const ImageMotion motion = image_motion(camera, streak.pixel, streak.depth, predicted);
    const Eigen::Vector2d predicted_extent = exposure_s * motion.rate;
    const Eigen::Vector2d extent = streak.extent.dot(predicted_extent) >= 0.0
                                       ? streak.extent
                                       : Eigen::Vector2d(-streak.extent);
    // Extent = T (A_v v + A_w w); A_v v is what the predicted translation draws.
    const Eigen::Vector2d from_translation =
        predicted_extent - exposure_s * motion.by_rotation * predicted.tail<3>();
    rows.push_back({extent - from_translation, exposure_s * motion.by_rotation});
  }
  std::vector<bool> inlier(rows.size(), true);
  Eigen::Vector3d rotation = predicted.tail<3>();
  for (int round = 0; round < 3; ++round) {
    const auto count = static_cast<int>(std::count(inlier.begin(), inlier.end(), true));
    if (count < settings.min_streaks) {
      return std::nullopt;
    }
    Eigen::MatrixXd design(2 * count, 3);
    Eigen::VectorXd target(2 * count);
    int row = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (inlier[i]) {
        design.middleRows<2>(2 * row) = rows[i].by_rotation;
        target.segment<2>(2 * row) = rows[i].target;
        ++row;
      }
    }
    rotation = design.colPivHouseholderQr().solve(target);
    bool changed = false;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const bool fits =
          (rows[i].by_rotation * rotation - rows[i].target).norm() <= settings.max_residual_px;
      changed = changed || fits != inlier[i];
      inlier[i] = fits;
    }
    if (!changed) {
      break;
    }
  }
  if (std::count(inlier.begin(), inlier.end(), true) < settings.min_streaks) {
    return std::nullopt;
  }
  Vector6d refined = predicted;
  refined.tail<3>() = rotation;
  return refined;
}

}  // namespace stillslam
