#include "stillslam/dense/splat_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

namespace stillslam {

SplatView overview(const SurfaceCloud& cloud, cv::Size size) {
  SplatView view;
  view.size = size;
  if (cloud.points.empty()) {
    return view;
  }
  // Median centre and spread: a few far stray points do not move the view.
  std::vector<float> xs, ys, zs;
  for (const cv::Point3f& p : cloud.points) {
    xs.push_back(p.x);
    ys.push_back(p.y);
    zs.push_back(p.z);
  }
  const auto quantile = [](std::vector<float>& values, double q) {
    const auto at = static_cast<std::ptrdiff_t>(q * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + at, values.end());
    return static_cast<double>(values[static_cast<std::size_t>(at)]);
  };
  const Eigen::Vector3d centre(quantile(xs, 0.5), quantile(ys, 0.5), quantile(zs, 0.5));
  const double spread = std::max(
      {quantile(xs, 0.95) - quantile(xs, 0.05), quantile(zs, 0.95) - quantile(zs, 0.05), 1.0});
  view.target = centre;
  view.eye = centre + Eigen::Vector3d(0.0, -0.75 * spread, -0.85 * spread);
  return view;
}

cv::Mat render_splats(const SurfaceCloud& cloud, const SplatView& view, double point_size) {
  const Eigen::Vector3d forward = (view.target - view.eye).normalized();
  const Eigen::Vector3d right = forward.cross(view.up).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  // Camera axes x right, y down, z forward (right x down = forward).
  Eigen::Matrix3d world_to_camera;
  world_to_camera.row(0) = right.transpose();
  world_to_camera.row(1) = down.transpose();
  world_to_camera.row(2) = forward.transpose();
  const double focal =
      0.5 * view.size.width / std::tan(0.5 * view.horizontal_fov_deg * std::numbers::pi / 180.0);
  const double cx = 0.5 * view.size.width;
  const double cy = 0.5 * view.size.height;
  // Light from over the viewer's shoulder.
  const Eigen::Vector3d light = (-forward - 0.5 * down + 0.3 * right).normalized();

  cv::Mat picture(view.size, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat depth(view.size, CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const cv::Point3f& p = cloud.points[i];
    const Eigen::Vector3d in_camera = world_to_camera * (Eigen::Vector3d(p.x, p.y, p.z) - view.eye);
    if (in_camera.z() <= 0.05) {
      continue;
    }
    const double u = focal * in_camera.x() / in_camera.z() + cx;
    const double v = focal * in_camera.y() / in_camera.z() + cy;
    const int half = std::max(0, static_cast<int>(0.5 * focal * point_size / in_camera.z()));
    const int u0 = static_cast<int>(std::lround(u));
    const int v0 = static_cast<int>(std::lround(v));
    if (u0 + half < 0 || v0 + half < 0 || u0 - half >= view.size.width ||
        v0 - half >= view.size.height) {
      continue;
    }
    cv::Vec3b colour = cloud.colours.empty() ? cv::Vec3b(160, 160, 160) : cloud.colours[i];
    if (!cloud.normals.empty()) {
      const cv::Point3f& n = cloud.normals[i];
      const double lit = std::abs(Eigen::Vector3d(n.x, n.y, n.z).normalized().dot(light));
      const double shade = 0.65 + 0.35 * lit;
      colour = cv::Vec3b(cv::saturate_cast<uchar>(colour[0] * shade),
                         cv::saturate_cast<uchar>(colour[1] * shade),
                         cv::saturate_cast<uchar>(colour[2] * shade));
    }
    const auto z = static_cast<float>(in_camera.z());
    for (int y = std::max(0, v0 - half); y <= std::min(view.size.height - 1, v0 + half); ++y) {
      for (int x = std::max(0, u0 - half); x <= std::min(view.size.width - 1, u0 + half); ++x) {
        if (z < depth.at<float>(y, x)) {
          depth.at<float>(y, x) = z;
          picture.at<cv::Vec3b>(y, x) = colour;
        }
      }
    }
  }
  return picture;
}

}  // namespace stillslam
