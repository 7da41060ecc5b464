#pragma once
// Images and motions for the enhancement tests: a textured scene with structure at every scale
// (random blobs of several sizes), and motion blur rendered the physical way, by averaging the
// image shifted along the camera's path over the exposure.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/geometry/se3.hpp"

namespace stillslam::test {

// A camera velocity as the kernels take it: translation (m/s) first, then rotation (rad/s).
inline Vector6d twist(const Eigen::Vector3d& translation, const Eigen::Vector3d& rotation) {
  Vector6d xi;
  xi << translation, rotation;
  return xi;
}

inline cv::Mat textured_image(int width, int height, unsigned seed) {
  cv::RNG rng(seed);
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(128, 128, 128));
  for (int i = 0; i < 400; ++i) {
    const cv::Point centre(rng.uniform(0, width), rng.uniform(0, height));
    const int radius = rng.uniform(2, 24);
    const cv::Scalar colour(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256));
    if (i % 2 == 0) {
      cv::circle(image, centre, radius, colour, cv::FILLED, cv::LINE_AA);
    } else {
      cv::rectangle(image, centre, centre + cv::Point(radius, radius / 2 + 1), colour, cv::FILLED);
    }
  }
  return image;
}

// The mean of `image` translated by `steps` evenly spaced sub-pixel shifts from -extent/2 to
// +extent/2 (pixels): a camera panning at constant speed over a fronto-parallel scene.
inline cv::Mat blur_by_translation(const cv::Mat& image, cv::Point2d extent, int steps = 64) {
  cv::Mat sum = cv::Mat::zeros(image.size(), CV_32FC(image.channels()));
  for (int k = 0; k < steps; ++k) {
    const double s = (k + 0.5) / steps - 0.5;
    const cv::Matx23d shift(1, 0, s * extent.x, 0, 1, s * extent.y);
    cv::Mat moved;
    cv::warpAffine(image, moved, shift, image.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    cv::Mat moved_f;
    moved.convertTo(moved_f, CV_32F);
    sum += moved_f;
  }
  cv::Mat blurred;
  sum.convertTo(blurred, image.type(), 1.0 / steps);
  return blurred;
}

// PSNR of `image` against `reference` inside `region` (away from the borders, where the
// rendered blur and the filters mirror differently).
inline double psnr_inside(const cv::Mat& image, const cv::Mat& reference, const cv::Rect& region) {
  return cv::PSNR(image(region), reference(region));
}

}  // namespace stillslam::test
