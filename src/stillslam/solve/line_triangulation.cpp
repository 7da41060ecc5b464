#include "stillslam/solve/line_triangulation.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>

namespace stillslam::solve {
namespace {

constexpr double kDegreesToRadians = std::numbers::pi / 180.0;

// A line through `point` along the unit `direction`.
struct PointDirection {
  Eigen::Vector3d point;
  Eigen::Vector3d direction;

  [[nodiscard]] double distance_to(const Eigen::Vector3d& x) const {
    return (x - point).cross(direction).norm();
  }
};

double inlier_threshold(const LineFromDepthSettings& settings, double depth) {
  return settings.inlier_base + settings.inlier_per_depth2 * depth * depth;
}

std::vector<std::size_t> inliers_of(const PointDirection& line,
                                    const std::vector<Eigen::Vector3d>& points,
                                    const LineFromDepthSettings& settings) {
  std::vector<std::size_t> inliers;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (line.distance_to(points[k]) <= inlier_threshold(settings, points[k].z())) {
      inliers.push_back(k);
    }
  }
  return inliers;
}

// Least squares: the centroid and the principal axis of the inliers' scatter.
PointDirection fit_line(const std::vector<Eigen::Vector3d>& points,
                        const std::vector<std::size_t>& inliers) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const std::size_t k : inliers) {
    centroid += points[k];
  }
  centroid /= static_cast<double>(inliers.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const std::size_t k : inliers) {
    const Eigen::Vector3d d = points[k] - centroid;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  return {centroid, solver.eigenvectors().col(2)};  // eigenvalues ascending
}

// Endpoints: where the viewing rays of the measured endpoints meet the 3-D line.
std::optional<LineSegment3d> endpoints_on(const PluckerLine& line, const PinholeCamera& camera,
                                          const Segment2d& segment, double min_ray_angle_deg) {
  const auto start =
      closest_point_to_ray(line, camera.unproject(segment.start, 1.0), min_ray_angle_deg);
  const auto end =
      closest_point_to_ray(line, camera.unproject(segment.end, 1.0), min_ray_angle_deg);
  if (!start || !end || start->z() <= 0.0 || end->z() <= 0.0) {
    return std::nullopt;
  }
  return LineSegment3d{*start, *end};
}

}  // namespace

std::optional<Eigen::Vector3d> closest_point_to_ray(const PluckerLine& line,
                                                    const Eigen::Vector3d& ray,
                                                    double min_angle_deg) {
  const Eigen::Vector3d u = line.direction().normalized();
  const Eigen::Vector3d r = ray.normalized();
  const Eigen::Vector3d p = line.closest_point_to_origin();
  // Minimise |p + t u - s r|^2 over (t, s): the common perpendicular of two lines.
  const double b = u.dot(r);
  const double sin2 = 1.0 - b * b;
  const double min_sin = std::sin(min_angle_deg * kDegreesToRadians);
  if (sin2 < min_sin * min_sin) {
    return std::nullopt;
  }
  const double d = u.dot(p);
  const double e = r.dot(p);
  const double t = (b * e - d) / sin2;
  const double s = (e - b * d) / sin2;
  if (s <= 0.0) {
    return std::nullopt;  // the line meets the ray behind the camera
  }
  return p + t * u;
}

std::optional<LineFromDepth> line_from_depth(const Segment2d& segment, const cv::Mat& depth,
                                             const PinholeCamera& camera,
                                             const LineFromDepthSettings& settings) {
  CV_Assert(depth.type() == CV_32FC1);
  const double length = segment.length();
  const int count = std::max(2, static_cast<int>(length / settings.sample_step) + 1);
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(count - 1);
    const Eigen::Vector2d pixel = segment.start + t * (segment.end - segment.start);
    const int x = static_cast<int>(std::lround(pixel.x()));
    const int y = static_cast<int>(std::lround(pixel.y()));
    if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) {
      continue;
    }
    const double z = depth.at<float>(y, x);
    if (z >= settings.min_depth && z <= settings.max_depth) {
      points.push_back(camera.unproject(pixel, z));
    }
  }
  LineFromDepth result;
  result.samples = static_cast<int>(points.size());
  if (result.samples < settings.min_inliers) {
    return std::nullopt;
  }

  std::mt19937 rng(settings.seed);
  std::vector<std::size_t> sample;
  std::vector<std::size_t> best_inliers;
  int iterations = settings.ransac_iterations;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    draw_distinct_indices(rng, points.size(), 2, sample);
    const Eigen::Vector3d direction = points[sample[1]] - points[sample[0]];
    if (direction.norm() < 1e-6) {
      continue;
    }
    auto inliers = inliers_of({points[sample[0]], direction.normalized()}, points, settings);
    if (inliers.size() > best_inliers.size()) {
      best_inliers = std::move(inliers);
      iterations = required_ransac_iterations(
          static_cast<double>(best_inliers.size()) / static_cast<double>(points.size()), 2,
          settings.probability, settings.ransac_iterations);
    }
  }
  if (best_inliers.size() < 2) {
    return std::nullopt;
  }
  // Refit on the inliers, then take the inliers of the refined line once more.
  const PointDirection refined = fit_line(points, best_inliers);
  best_inliers = inliers_of(refined, points, settings);
  result.inliers = static_cast<int>(best_inliers.size());
  if (result.inliers < settings.min_inliers ||
      static_cast<double>(result.inliers) <
          settings.min_inlier_fraction * static_cast<double>(result.samples)) {
    return std::nullopt;
  }
  const PointDirection fitted = fit_line(points, best_inliers);
  const PluckerLine line = PluckerLine::through(fitted.point, fitted.point + fitted.direction);
  const auto endpoints = endpoints_on(line, camera, segment, settings.min_ray_angle_deg);
  if (!endpoints) {
    return std::nullopt;
  }
  result.segment = *endpoints;
  return result;
}

std::optional<LineSegment3d> triangulate_line(const PinholeCamera& camera,
                                              const SE3& T_camera1_world, const Segment2d& segment1,
                                              const SE3& T_camera2_world, const Segment2d& segment2,
                                              const LineTriangulationSettings& settings) {
  // The plane through a camera centre and its image line l: a_c . X_c = 0 with a_c = K^T l; in
  // world coordinates (X_c = R X_w + t) a_w = R^T a_c and d_w = a_c . t.
  const Eigen::Matrix3d k = camera.intrinsic_matrix_eigen();
  const auto world_plane = [&k](const SE3& T_camera_world, const Segment2d& segment) {
    const Eigen::Vector3d normal_camera = k.transpose() * segment.line();
    Eigen::Vector4d plane;
    plane << T_camera_world.rotation().conjugate() * normal_camera,
        normal_camera.dot(T_camera_world.translation());
    return plane;
  };
  const Eigen::Vector4d plane1 = world_plane(T_camera1_world, segment1);
  const Eigen::Vector4d plane2 = world_plane(T_camera2_world, segment2);
  const Eigen::Vector3d a1 = plane1.head<3>();
  const Eigen::Vector3d a2 = plane2.head<3>();
  const Eigen::Vector3d direction = a1.cross(a2);
  if (direction.norm() <
      std::sin(settings.min_plane_angle_deg * kDegreesToRadians) * a1.norm() * a2.norm()) {
    return std::nullopt;
  }
  // For X on both planes, X x (a1 x a2) = a1 (a2 . X) - a2 (a1 . X) = d1 a2 - d2 a1.
  const PluckerLine line_world(plane1.w() * a2 - plane2.w() * a1, direction);
  const auto endpoints = endpoints_on(line_world.transformed(T_camera1_world), camera, segment1,
                                      settings.min_ray_angle_deg);
  if (!endpoints) {
    return std::nullopt;
  }
  const SE3 T_world_camera1 = T_camera1_world.inverse();
  const LineSegment3d world{T_world_camera1 * endpoints->start, T_world_camera1 * endpoints->end};
  if ((T_camera2_world * world.start).z() <= 0.0 || (T_camera2_world * world.end).z() <= 0.0) {
    return std::nullopt;
  }
  return world;
}

}  // namespace stillslam::solve
