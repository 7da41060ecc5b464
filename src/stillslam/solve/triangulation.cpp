#include "stillslam/solve/triangulation.hpp"

#include <cmath>

#include <Eigen/SVD>

namespace stillslam::solve {
namespace {

Eigen::Vector3d normalised_ray(const PinholeCamera& camera, const Eigen::Vector2d& pixel) {
  return {(pixel.x() - camera.cx()) / camera.fx(), (pixel.y() - camera.cy()) / camera.fy(), 1.0};
}

// Squared reprojection error of a world point, or nullopt when it is not in front of the camera.
std::optional<double> squared_reprojection_error(const PinholeCamera& camera,
                                                 const TriangulationView& view,
                                                 const Eigen::Vector3d& point_world) {
  const Eigen::Vector3d point_camera = view.T_camera_world * point_world;
  if (!(point_camera.z() > 0.0)) {
    return std::nullopt;
  }
  return (camera.project(point_camera) - view.pixel).squaredNorm();
}

}  // namespace

std::string_view rejection_name(TriangulationRejection reason) {
  switch (reason) {
    case TriangulationRejection::accepted:
      return "accepted";
    case TriangulationRejection::insufficient_parallax:
      return "insufficient_parallax";
    case TriangulationRejection::degenerate:
      return "degenerate";
    case TriangulationRejection::behind_first_camera:
      return "behind_first_camera";
    case TriangulationRejection::behind_second_camera:
      return "behind_second_camera";
    case TriangulationRejection::reprojection_first:
      return "reprojection_first";
    case TriangulationRejection::reprojection_second:
      return "reprojection_second";
    case TriangulationRejection::scale_inconsistent:
      return "scale_inconsistent";
  }
  return "unknown";
}

std::optional<Eigen::Vector3d> triangulate_linear(const PinholeCamera& camera_first,
                                                  const TriangulationView& first,
                                                  const PinholeCamera& camera_second,
                                                  const TriangulationView& second) {
  // Normalised coordinates keep the 4x4 system well conditioned (no pixel-sized entries).
  const Eigen::Vector3d x1 = normalised_ray(camera_first, first.pixel);
  const Eigen::Vector3d x2 = normalised_ray(camera_second, second.pixel);
  const Eigen::Matrix<double, 3, 4> P1 = first.T_camera_world.matrix3x4();
  const Eigen::Matrix<double, 3, 4> P2 = second.T_camera_world.matrix3x4();

  Eigen::Matrix4d A;
  A.row(0) = x1.x() * P1.row(2) - P1.row(0);
  A.row(1) = x1.y() * P1.row(2) - P1.row(1);
  A.row(2) = x2.x() * P2.row(2) - P2.row(0);
  A.row(3) = x2.y() * P2.row(2) - P2.row(1);

  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d homogeneous = svd.matrixV().col(3);
  // A point at infinity (w ~ 0 relative to the direction) has no Euclidean position.
  if (!(std::abs(homogeneous.w()) > 1e-12 * homogeneous.head<3>().norm())) {
    return std::nullopt;
  }
  const Eigen::Vector3d point = homogeneous.head<3>() / homogeneous.w();
  if (!point.allFinite()) {
    return std::nullopt;
  }
  return point;
}

TriangulationResult triangulate_checked(const PinholeCamera& camera_first,
                                        const TriangulationView& first,
                                        const PinholeCamera& camera_second,
                                        const TriangulationView& second,
                                        const TriangulationSettings& settings) {
  TriangulationResult result;
  const auto reject = [&result](TriangulationRejection reason) {
    result.reason = reason;
    result.point_world.reset();
    return result;
  };

  // Parallax between the viewing rays expressed in the world frame.
  const Eigen::Vector3d ray1 =
      first.T_camera_world.rotation().conjugate() * normalised_ray(camera_first, first.pixel);
  const Eigen::Vector3d ray2 =
      second.T_camera_world.rotation().conjugate() * normalised_ray(camera_second, second.pixel);
  result.parallax_cosine = ray1.dot(ray2) / (ray1.norm() * ray2.norm());
  const Eigen::Vector3d centre1 = first.T_camera_world.inverse().translation();
  const Eigen::Vector3d centre2 = second.T_camera_world.inverse().translation();
  // Coincident centres give no baseline whatever the rays do (a pure rotation).
  const bool no_baseline = (centre2 - centre1).norm() <= 1e-12 * (1.0 + centre1.norm());
  if (no_baseline || !(result.parallax_cosine > 0.0) ||
      !(result.parallax_cosine < settings.max_parallax_cosine)) {
    return reject(TriangulationRejection::insufficient_parallax);
  }

  const std::optional<Eigen::Vector3d> point =
      triangulate_linear(camera_first, first, camera_second, second);
  if (!point) {
    return reject(TriangulationRejection::degenerate);
  }

  const auto error1 = squared_reprojection_error(camera_first, first, *point);
  if (!error1) {
    return reject(TriangulationRejection::behind_first_camera);
  }
  const auto error2 = squared_reprojection_error(camera_second, second, *point);
  if (!error2) {
    return reject(TriangulationRejection::behind_second_camera);
  }
  if (*error1 > settings.reprojection_chi2 * first.sigma2) {
    return reject(TriangulationRejection::reprojection_first);
  }
  if (*error2 > settings.reprojection_chi2 * second.sigma2) {
    return reject(TriangulationRejection::reprojection_second);
  }

  if (settings.check_scale_consistency) {
    // A keypoint found at a coarser octave in one view looks larger there, so it is closer to that
    // camera: the distance ratio d2/d1 should match the octave ratio s1/s2 within the factor.
    const double distance1 = (*point - centre1).norm();
    const double distance2 = (*point - centre2).norm();
    if (!(distance1 > 0.0) || !(distance2 > 0.0)) {
      return reject(TriangulationRejection::degenerate);
    }
    const double distance_ratio = distance2 / distance1;
    const double octave_ratio = first.octave_scale / second.octave_scale;
    if (distance_ratio * settings.scale_consistency_factor < octave_ratio ||
        distance_ratio > octave_ratio * settings.scale_consistency_factor) {
      return reject(TriangulationRejection::scale_inconsistent);
    }
  }

  result.reason = TriangulationRejection::accepted;
  result.point_world = *point;
  return result;
}

}  // namespace stillslam::solve
