#pragma once
// A binary image kept as runs of equal pixels in row-major order: a keyframe's dynamic mask costs
// 4 bytes per run (two per row a mask crosses) instead of width x height bytes, so every
// keyframe of a long run can keep one.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace stillslam {

class RunLengthMask {
 public:
  RunLengthMask() = default;  // no image: decodes to nothing set

  // `mask`: CV_8UC1, non-zero = set. Throws std::invalid_argument for another type.
  static RunLengthMask encode(const cv::Mat& mask);

  // CV_8UC1 of `size`, 255 where set. A mask encoded from an image of another size (or none)
  // decodes to all zero at `size` only when it is empty; otherwise the sizes must agree
  // (std::invalid_argument).
  [[nodiscard]] cv::Mat decode(cv::Size size) const;

  [[nodiscard]] bool any_set() const { return runs_.size() > 1; }
  [[nodiscard]] cv::Size size() const { return size_; }
  [[nodiscard]] std::size_t bytes() const { return runs_.size() * sizeof(std::uint32_t); }

 private:
  cv::Size size_;
  // Alternating run lengths, starting with an unset run (possibly of length 0).
  std::vector<std::uint32_t> runs_;
};

}  // namespace stillslam
