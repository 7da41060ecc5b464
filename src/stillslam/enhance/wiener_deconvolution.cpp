#include "stillslam/enhance/wiener_deconvolution.hpp"

#include <opencv2/imgproc.hpp>  // divSpectrums
#include <stdexcept>

namespace stillslam {

cv::Mat wiener_deconvolve(const cv::Mat& blurred, const cv::Mat& psf, double noise_to_signal,
                          bool mirror_borders) {
  if (blurred.type() != CV_32F || psf.type() != CV_32F || psf.rows % 2 == 0 || psf.cols % 2 == 0) {
    throw std::invalid_argument("wiener_deconvolve: CV_32F image and odd-sized CV_32F kernel");
  }
  const int radius_x = psf.cols / 2;
  const int radius_y = psf.rows / 2;
  // Mirror a margin of twice the kernel's reach (or none), then pad to a size the FFT likes.
  const int margin_x = mirror_borders ? 2 * radius_x + 1 : radius_x;
  const int margin_y = mirror_borders ? 2 * radius_y + 1 : radius_y;
  const int width = cv::getOptimalDFTSize(blurred.cols + 2 * margin_x);
  const int height = cv::getOptimalDFTSize(blurred.rows + 2 * margin_y);
  cv::Mat padded;
  cv::copyMakeBorder(blurred, padded, margin_y, height - blurred.rows - margin_y, margin_x,
                     width - blurred.cols - margin_x, cv::BORDER_REFLECT);

  // The kernel in the top-left corner: its spectrum is K times the phase of a shift by its
  // radius, so the estimate comes out shifted by -radius, which the crop below undoes. Only its
  // first rows are non-zero, which the DFT skips through.
  cv::Mat kernel = cv::Mat::zeros(height, width, CV_32F);
  psf.copyTo(kernel(cv::Rect(0, 0, psf.cols, psf.rows)));
  // Real-input spectra in OpenCV's packed (CCS) layout: half the work of complex ones.
  cv::Mat image_spectrum;
  cv::Mat kernel_spectrum;
  cv::dft(padded, image_spectrum);
  cv::dft(kernel, kernel_spectrum, 0, psf.rows);
  // conj(K) G / (|K|^2 + nsr). The constant nsr enters as the spectrum of nsr times a unit
  // impulse, which puts it in the packed layout's real slots only.
  cv::Mat numerator;
  cv::mulSpectrums(image_spectrum, kernel_spectrum, numerator, 0, /*conjB=*/true);
  cv::Mat power;
  cv::mulSpectrums(kernel_spectrum, kernel_spectrum, power, 0, /*conjB=*/true);
  cv::Mat impulse = cv::Mat::zeros(height, width, CV_32F);
  impulse.at<float>(0, 0) = static_cast<float>(noise_to_signal);
  cv::Mat regulariser;
  cv::dft(impulse, regulariser, 0, 1);
  power += regulariser;
  cv::Mat estimate_spectrum;
  cv::divSpectrums(numerator, power, estimate_spectrum, 0);

  cv::Mat estimate;
  cv::idft(estimate_spectrum, estimate, cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  return estimate(cv::Rect(margin_x - radius_x, margin_y - radius_y, blurred.cols, blurred.rows))
      .clone();
}

}  // namespace stillslam
