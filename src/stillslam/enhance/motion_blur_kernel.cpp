#include "stillslam/enhance/motion_blur_kernel.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace stillslam {
namespace {

// Image offsets from the mid-exposure position at `count` instants spread over `exposure_s`.
std::vector<Eigen::Vector2d> path_offsets(const PinholeCamera& camera, const Eigen::Vector3d& point,
                                          const Vector6d& velocity, double exposure_s, int count) {
  const Eigen::Vector2d centre = camera.project(point);
  std::vector<Eigen::Vector2d> offsets;
  offsets.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double t = exposure_s * ((k + 0.5) / count - 0.5);
    const Eigen::Vector3d moved = SE3::exp(t * velocity) * point;
    if (moved.z() > 1e-6) {
      offsets.push_back(camera.project(moved) - centre);
    }
  }
  return offsets;
}

double path_length(const std::vector<Eigen::Vector2d>& offsets) {
  double length = 0.0;
  for (std::size_t k = 1; k < offsets.size(); ++k) {
    length += (offsets[k] - offsets[k - 1]).norm();
  }
  // Each sample stands for 1/count of the exposure: the path runs half a step past the ends.
  return offsets.size() > 1 ? length * static_cast<double>(offsets.size()) /
                                  static_cast<double>(offsets.size() - 1)
                            : 0.0;
}

// The PSF of a path given as offsets from the mid-exposure position, each an equal share of
// the exposure and at most half a pixel from the next: each share splatted bilinearly.
MotionBlurKernel rasterise_path(const std::vector<Eigen::Vector2d>& offsets, double length) {
  double reach = 0.0;
  for (const auto& offset : offsets) {
    reach = std::max({reach, std::abs(offset.x()), std::abs(offset.y())});
  }
  const int radius = static_cast<int>(std::ceil(reach)) + 1;
  MotionBlurKernel kernel;
  kernel.length_px = length;
  kernel.psf = cv::Mat::zeros(2 * radius + 1, 2 * radius + 1, CV_32F);
  if (offsets.empty()) {
    kernel.psf.at<float>(radius, radius) = 1.0F;
    return kernel;
  }
  for (const auto& offset : offsets) {
    const double x = radius + offset.x();
    const double y = radius + offset.y();
    const int x0 = static_cast<int>(std::floor(x));
    const int y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0;
    const double fy = y - y0;
    kernel.psf.at<float>(y0, x0) += static_cast<float>((1 - fx) * (1 - fy));
    kernel.psf.at<float>(y0, x0 + 1) += static_cast<float>(fx * (1 - fy));
    kernel.psf.at<float>(y0 + 1, x0) += static_cast<float>((1 - fx) * fy);
    kernel.psf.at<float>(y0 + 1, x0 + 1) += static_cast<float>(fx * fy);
  }
  kernel.psf /= cv::sum(kernel.psf)[0];
  return kernel;
}

}  // namespace

MotionBlurKernel motion_blur_kernel(const PinholeCamera& camera, const Eigen::Vector2d& pixel,
                                    double depth, const Vector6d& velocity, double exposure_s,
                                    int samples, double max_length_px) {
  const Eigen::Vector3d point = camera.unproject(pixel, depth);
  auto offsets = path_offsets(camera, point, velocity, exposure_s, std::max(samples, 2));
  double length = path_length(offsets);
  if (length > max_length_px && length > 0.0) {
    exposure_s *= max_length_px / length;
    offsets = path_offsets(camera, point, velocity, exposure_s, std::max(samples, 2));
    length = path_length(offsets);
  }
  // Splats at most half a pixel apart, so the rasterised path has no gaps.
  const int needed = static_cast<int>(std::ceil(2.0 * length)) + 1;
  if (needed > static_cast<int>(offsets.size())) {
    offsets = path_offsets(camera, point, velocity, exposure_s, needed);
  }
  return rasterise_path(offsets, length);
}

MotionBlurKernel linear_motion_blur_kernel(const Eigen::Vector2d& extent) {
  const double length = extent.norm();
  // Instants at the centres of equal parts of the exposure, as path_offsets takes them, at most
  // half a pixel apart.
  const int count = static_cast<int>(std::ceil(2.0 * length)) + 1;
  std::vector<Eigen::Vector2d> offsets;
  offsets.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    offsets.push_back(((k + 0.5) / count - 0.5) * extent);
  }
  return rasterise_path(offsets, length);
}

Eigen::Vector2d kernel_extent(const MotionBlurKernel& kernel) {
  // The PSF's principal axis: for a straight streak of length L its variance along the streak
  // is L^2 / 12 and across it 0, so the axis is the streak's direction.
  const int radius_x = kernel.psf.cols / 2;
  const int radius_y = kernel.psf.rows / 2;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
  double total = 0.0;
  for (int y = 0; y < kernel.psf.rows; ++y) {
    for (int x = 0; x < kernel.psf.cols; ++x) {
      const double weight = kernel.psf.at<float>(y, x);
      const Eigen::Vector2d offset(x - radius_x, y - radius_y);
      mean += weight * offset;
      second += weight * offset * offset.transpose();
      total += weight;
    }
  }
  if (!(total > 0.0)) {
    return Eigen::Vector2d::Zero();
  }
  mean /= total;
  const Eigen::Matrix2d covariance = second / total - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(covariance);
  return kernel.length_px * solver.eigenvectors().col(1);  // the larger eigenvalue's axis
}

cv::Mat apply_psf(const cv::Mat& image, const cv::Mat& psf) {
  // filter2D correlates; convolution is correlation with the kernel turned by 180 degrees.
  cv::Mat turned;
  cv::flip(psf, turned, -1);
  cv::Mat blurred;
  cv::filter2D(image, blurred, -1, turned, cv::Point(-1, -1), 0.0, cv::BORDER_REFLECT);
  return blurred;
}

}  // namespace stillslam
