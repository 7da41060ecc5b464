#include "stillslam/camera/depth_registration.hpp"

#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "stillslam/util/error.hpp"

namespace stillslam {

namespace {

// A gap narrower than this (pixels) between two readings of one surface is a sampling hole
// (the colour grid is finer than the depth grid there), not an occlusion shadow.
constexpr float kHoleSurfaceRelativeDepth = 0.02F;

// Fills one-pixel holes left by rounding where the colour camera samples more densely than the
// depth camera: a pixel without depth between two readings of the same surface (left/right or
// above/below) takes their mean. Occlusion shadows are wider and stay empty.
void fill_sampling_holes(cv::Mat& depth) {
  const cv::Mat source = depth.clone();
  for (int v = 1; v + 1 < depth.rows; ++v) {
    const float* above = source.ptr<float>(v - 1);
    const float* row = source.ptr<float>(v);
    const float* below = source.ptr<float>(v + 1);
    float* out = depth.ptr<float>(v);
    for (int u = 1; u + 1 < depth.cols; ++u) {
      if (row[u] > 0.0F) {
        continue;
      }
      const auto same_surface = [](float a, float b) {
        return a > 0.0F && b > 0.0F && std::abs(a - b) <= kHoleSurfaceRelativeDepth * a;
      };
      if (same_surface(row[u - 1], row[u + 1])) {
        out[u] = 0.5F * (row[u - 1] + row[u + 1]);
      } else if (same_surface(above[u], below[u])) {
        out[u] = 0.5F * (above[u] + below[u]);
      }
    }
  }
}

}  // namespace

DepthRegistration::DepthRegistration(DepthCameraCalibration depth, PinholeCamera colour)
    : depth_(std::move(depth)), colour_(std::move(colour)) {}

cv::Mat DepthRegistration::register_to_colour(const cv::Mat& depth) const {
  const PinholeCamera& source = depth_.camera;
  if (depth.type() != CV_32FC1 || depth.cols != source.width() || depth.rows != source.height()) {
    throw Error(
        fmt::format("depth registration: expected a {}x{} CV_32FC1 depth image, got {}x{} "
                    "(type {})",
                    source.width(), source.height(), depth.cols, depth.rows, depth.type()));
  }
  const Eigen::Matrix3f rotation = depth_.colour_from_depth.rotation_matrix().cast<float>();
  const Eigen::Vector3f translation = depth_.colour_from_depth.translation().cast<float>();
  const RadialTangentialDistortion& distortion = colour_.distortion();
  const bool distorted = !distortion.is_zero();

  cv::Mat registered(colour_.height(), colour_.width(), CV_32FC1, cv::Scalar(0.0F));
  const auto inverse_fx = static_cast<float>(1.0 / source.fx());
  const auto inverse_fy = static_cast<float>(1.0 / source.fy());
  const auto cx = static_cast<float>(source.cx());
  const auto cy = static_cast<float>(source.cy());
  const auto colour_fx = static_cast<float>(colour_.fx());
  const auto colour_fy = static_cast<float>(colour_.fy());
  const auto colour_cx = static_cast<float>(colour_.cx());
  const auto colour_cy = static_cast<float>(colour_.cy());
  std::vector<float> ray_x(static_cast<std::size_t>(depth.cols));
  for (int u = 0; u < depth.cols; ++u) {
    ray_x[static_cast<std::size_t>(u)] = (static_cast<float>(u) - cx) * inverse_fx;
  }
  for (int v = 0; v < depth.rows; ++v) {
    const float* row = depth.ptr<float>(v);
    const float ray_y = (static_cast<float>(v) - cy) * inverse_fy;
    for (int u = 0; u < depth.cols; ++u) {
      const float z = row[u];
      if (!(z > 0.0F)) {
        continue;
      }
      const Eigen::Vector3f p =
          rotation * Eigen::Vector3f(ray_x[static_cast<std::size_t>(u)] * z, ray_y * z, z) +
          translation;
      if (!(p.z() > 0.0F)) {
        continue;
      }
      float x = p.x() / p.z();
      float y = p.y() / p.z();
      if (distorted) {
        const Eigen::Vector2d d = distortion.distort({x, y});
        x = static_cast<float>(d.x());
        y = static_cast<float>(d.y());
      }
      const int column = cvRound(colour_fx * x + colour_cx);
      const int line = cvRound(colour_fy * y + colour_cy);
      if (column < 0 || line < 0 || column >= colour_.width() || line >= colour_.height()) {
        continue;
      }
      // z-buffer: where two surfaces land on one colour pixel, the colour camera sees the nearer.
      float& target = registered.at<float>(line, column);
      if (target == 0.0F || p.z() < target) {
        target = p.z();
      }
    }
  }
  fill_sampling_holes(registered);
  return registered;
}

}  // namespace stillslam
