#pragma once
// Non-blind deconvolution with the Wiener filter: for a known point spread function K and noise
// to signal power ratio nsr, the least-squares estimate of the sharp image is, per frequency,
//   F = conj(K) G / (|K|^2 + nsr)
// (Gonzalez & Woods, Digital Image Processing, sec. 5.8). One FFT pair per image: fast enough
// for tiles of a 640x480 frame in a few milliseconds, where Richardson-Lucy needs tens of
// iterations for the same sharpness.
#include <opencv2/core.hpp>

namespace stillslam {

// `blurred`: CV_32F single channel; `psf`: CV_32F, odd size, sums to 1 (see motion_blur_kernel).
// The FFT wraps around, so the image's borders need context: with `mirror_borders` the image is
// mirrored by twice the kernel's reach first; without, the caller has included that much real
// context around what it keeps (a tile of a larger image), and the estimate there is less
// reliable. The result has `blurred`'s size and type and is not clamped.
[[nodiscard]] cv::Mat wiener_deconvolve(const cv::Mat& blurred, const cv::Mat& psf,
                                        double noise_to_signal, bool mirror_borders = true);

}  // namespace stillslam
