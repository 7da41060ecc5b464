#include "stillslam/dense/surface_colouring.hpp"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

namespace stillslam {

SurfaceColouring::SurfaceColouring(const SurfaceCloud& cloud, const PinholeCamera& camera,
                                   double agreement)
    : cloud_(cloud),
      camera_(camera),
      agreement_(agreement),
      sums_(cloud.size(), cv::Vec3f(0, 0, 0)),
      counts_(cloud.size(), 0) {}

void SurfaceColouring::add(const DenseFrame& frame) {
  const SE3 world_to_camera = frame.camera_to_world.inverse();
  // Each point is written by one task only: the result does not depend on the schedule.
  tbb::parallel_for(std::size_t{0}, cloud_.size(), [&](std::size_t i) {
    const cv::Point3f& p = cloud_.points[i];
    const Eigen::Vector3d in_camera = world_to_camera * Eigen::Vector3d(p.x, p.y, p.z);
    if (in_camera.z() <= 0.0) {
      return;
    }
    const Eigen::Vector2d pixel = camera_.project(in_camera);
    const int u = static_cast<int>(std::lround(pixel.x()));
    const int v = static_cast<int>(std::lround(pixel.y()));
    if (u < 0 || v < 0 || u >= frame.depth.cols || v >= frame.depth.rows) {
      return;
    }
    const float depth = frame.depth.at<float>(v, u);
    if (depth <= 0.0F || std::abs(depth - in_camera.z()) > agreement_) {
      return;
    }
    const cv::Vec3b& colour = frame.colour.at<cv::Vec3b>(v, u);
    sums_[i] += cv::Vec3f(colour[0], colour[1], colour[2]);
    ++counts_[i];
  });
}

std::size_t SurfaceColouring::coloured() const {
  return static_cast<std::size_t>(
      std::count_if(counts_.begin(), counts_.end(), [](int count) { return count > 0; }));
}

std::vector<cv::Vec3b> SurfaceColouring::colours() const {
  std::vector<cv::Vec3b> colours(sums_.size(), cv::Vec3b(128, 128, 128));
  for (std::size_t i = 0; i < sums_.size(); ++i) {
    if (counts_[i] > 0) {
      const cv::Vec3f mean = sums_[i] / static_cast<float>(counts_[i]);
      colours[i] = cv::Vec3b(cv::saturate_cast<uchar>(mean[0]), cv::saturate_cast<uchar>(mean[1]),
                             cv::saturate_cast<uchar>(mean[2]));
    }
  }
  return colours;
}

}  // namespace stillslam
