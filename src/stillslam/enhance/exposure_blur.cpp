#include "stillslam/enhance/exposure_blur.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "stillslam/enhance/median_depth.hpp"

namespace stillslam {
cv::Mat render_exposure_blur(const cv::Mat& colour, const cv::Mat& depth_m,
                             const PinholeCamera& camera,
                             const std::vector<SE3>& sample_from_frame) {
  if (colour.depth() != CV_8U || depth_m.type() != CV_32F || depth_m.size() != colour.size()) {
    throw std::invalid_argument(
        "render_exposure_blur: an 8-bit image and CV_32F depth of its size are needed");
  }
  if (sample_from_frame.empty()) {
    return colour.clone();
  }
  // No depth at all: an indoor scene's typical distance.
  const auto fallback = static_cast<float>(
      median_depth(depth_m, cv::Rect(0, 0, depth_m.cols, depth_m.rows)).value_or(2.0));
  // The frame's pixels as 3-D points, once.
  cv::Mat points(colour.size(), CV_32FC3);
  for (int y = 0; y < colour.rows; ++y) {
    const float* depth_row = depth_m.ptr<float>(y);
    auto* point_row = points.ptr<cv::Vec3f>(y);
    for (int x = 0; x < colour.cols; ++x) {
      const float d = std::isfinite(depth_row[x]) && depth_row[x] > 0.0F ? depth_row[x] : fallback;
      const Eigen::Vector3d p = camera.unproject(Eigen::Vector2d(x, y), d);
      point_row[x] = cv::Vec3f(static_cast<float>(p.x()), static_cast<float>(p.y()),
                               static_cast<float>(p.z()));
    }
  }
  cv::Mat sum = cv::Mat::zeros(colour.size(), CV_32FC(colour.channels()));
  cv::Mat map_x(colour.size(), CV_32F);
  cv::Mat map_y(colour.size(), CV_32F);
  cv::Mat view;
  cv::Mat view_f;
  for (const SE3& transform : sample_from_frame) {
    const Eigen::Matrix3f rotation = transform.rotation_matrix().cast<float>();
    const Eigen::Vector3f translation = transform.translation().cast<float>();
    for (int y = 0; y < colour.rows; ++y) {
      const auto* point_row = points.ptr<cv::Vec3f>(y);
      float* mx = map_x.ptr<float>(y);
      float* my = map_y.ptr<float>(y);
      for (int x = 0; x < colour.cols; ++x) {
        const Eigen::Vector3f p =
            rotation * Eigen::Vector3f(point_row[x][0], point_row[x][1], point_row[x][2]) +
            translation;
        // Where this pixel's point lands in the moved camera is its flow; the moved view at
        // pixel x shows what the frame has at x minus that flow.
        const Eigen::Vector2d moved =
            p.z() > 1e-3F ? camera.project(p.cast<double>()) : Eigen::Vector2d(x, y);
        mx[x] = static_cast<float>(2.0 * x - moved.x());
        my[x] = static_cast<float>(2.0 * y - moved.y());
      }
    }
    cv::remap(colour, view, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REFLECT);
    view.convertTo(view_f, CV_32F);
    sum += view_f;
  }
  cv::Mat blurred;
  sum.convertTo(blurred, colour.type(), 1.0 / static_cast<double>(sample_from_frame.size()));
  return blurred;
}

}  // namespace stillslam
