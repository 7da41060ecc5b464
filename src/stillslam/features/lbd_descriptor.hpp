#pragma once
// The Line Band Descriptor (LBD) of Zhang & Koch 2013 ("An efficient and robust line segment
// matching approach based on LBD descriptor and pairwise geometric consistency", JVCIR 24),
// computed only from the pixels of each segment's line support region (LSR) on a gradient image
// made once per image (or octave) and shared by every segment: m bands of w rows along the
// segment, each pixel's gradient expressed in the line's frame (d_perp, d_L), weighted by the
// global and the local Gaussians, band descriptors from the mean and standard deviation of the
// four accumulated sums, and the 256-bit binary string from pairwise comparisons of the bands.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace stillslam {

// The paper's m: 9 bands. The binary string compares 32 of the 36 band pairs (8 bits each),
// which is what makes it 256 bits like ORB's, so m is fixed.
inline constexpr int kLbdBands = 9;
inline constexpr int kLbdBandValues = 8;  // BD_j = (M_j, S_j), 4 means and 4 deviations
inline constexpr int kLbdFloatSize = kLbdBands * kLbdBandValues;
inline constexpr int kLbdBytes = 32;

struct LbdSettings {
  int band_width = 7;  // the paper's w, rows per band (its experiments use m = 9, w = 7)
};

// Sobel gradients of one image (or octave), CV_16SC1 each; made once and shared by every
// segment found on it.
struct ImageGradients {
  cv::Mat dx;
  cv::Mat dy;

  // `grey`: CV_8UC1.
  [[nodiscard]] static ImageGradients of(const cv::Mat& grey);
  [[nodiscard]] cv::Size size() const { return dx.size(); }
};

class LbdDescriptor {
 public:
  // Throws stillslam::Error for a band width below 1.
  explicit LbdDescriptor(LbdSettings settings = {});

  // The float LBD (8m values, band by band: 4 means then 4 deviations) of the segment from
  // `start` to `end`, in the pixels of the image `gradients` was made from. The line's direction
  // is chosen by its gradient (the mean gradient across it points along d_perp), so the
  // descriptor does not depend on which endpoint comes first. All zeros when no LSR pixel lies
  // in the image or the region is flat.
  [[nodiscard]] std::array<float, kLbdFloatSize> describe_float(const ImageGradients& gradients,
                                                                const Eigen::Vector2f& start,
                                                                const Eigen::Vector2f& end) const;

  // The binary string: for each of 32 band pairs (i, j), bit k of byte p is BD_i[k] > BD_j[k].
  static void binarise(const std::array<float, kLbdFloatSize>& lbd, std::uint8_t* out);

  // describe_float then binarise into the 32 bytes at `out`.
  void describe(const ImageGradients& gradients, const Eigen::Vector2f& start,
                const Eigen::Vector2f& end, std::uint8_t* out) const;

  [[nodiscard]] const LbdSettings& settings() const { return settings_; }

 private:
  LbdSettings settings_;
  // Per LSR row (m w of them): the global Gaussian f_g of the row's distance to the centre row;
  // per band j and row of B_{j-1}, B_j, B_{j+1}: f_l of the row's distance to B_j's centre row.
  std::vector<float> global_weights_;
  std::vector<float> local_weights_;  // 3 w per band
};

}  // namespace stillslam
