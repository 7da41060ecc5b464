#pragma once
// The blur a moving camera paints at one pixel: the path the scene point seen there takes
// across the image while the shutter is open. With the camera's velocity (a twist per second,
// from the tracker's constant-velocity model), the exposure time and the point's depth, the
// path is exact for a rigid scene; rasterised and normalised it is the point spread function
// (PSF) of that part of the image: blurred = sharp (*) PSF.
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"

namespace stillslam {

struct MotionBlurKernel {
  // CV_32F, odd square size, sums to 1; the centre pixel is the point's mid-exposure position,
  // and kernel(cy + dy, cx + dx) is the share of the exposure the point spent offset by
  // (dx, dy). Convolution (not correlation) with it blurs.
  cv::Mat psf;
  double length_px = 0.0;  // length of the path, pixels
};

// `velocity`: the camera's motion per second as T_cam(t)_cam(0) = exp(t * velocity), the
// twist (translation first, then rotation, as SE3::exp takes it) that moves points from the
// camera at mid-exposure into the camera t seconds later. The path is sampled at `samples`
// instants across [-exposure/2, exposure/2]. A path longer than `max_length_px` is shortened
// to it about its middle (the prediction past that is not to be trusted).
[[nodiscard]] MotionBlurKernel motion_blur_kernel(const PinholeCamera& camera,
                                                  const Eigen::Vector2d& pixel, double depth,
                                                  const Vector6d& velocity, double exposure_s,
                                                  int samples, double max_length_px);

// A straight streak at constant speed: the mid-exposure position at its middle, `extent` the
// offset from its start to its end (pixels).
[[nodiscard]] MotionBlurKernel linear_motion_blur_kernel(const Eigen::Vector2d& extent);

// The straight streak that best stands for `kernel`: its length along the PSF's principal axis
// (the sign is arbitrary: a PSF does not say which way the path ran).
[[nodiscard]] Eigen::Vector2d kernel_extent(const MotionBlurKernel& kernel);

// Convolves `image` (any type cv::filter2D takes) with `psf` as the camera's motion does.
[[nodiscard]] cv::Mat apply_psf(const cv::Mat& image, const cv::Mat& psf);

}  // namespace stillslam
