#include "stillslam/util/run_length_mask.hpp"

#include <stdexcept>

namespace stillslam {

RunLengthMask RunLengthMask::encode(const cv::Mat& mask) {
  RunLengthMask encoded;
  if (mask.empty()) {
    return encoded;
  }
  if (mask.type() != CV_8UC1) {
    throw std::invalid_argument("RunLengthMask: the mask must be CV_8UC1");
  }
  encoded.size_ = mask.size();
  bool set = false;
  std::uint32_t run = 0;
  for (int row = 0; row < mask.rows; ++row) {
    const auto* pixel = mask.ptr<std::uint8_t>(row);
    for (int col = 0; col < mask.cols; ++col) {
      if ((pixel[col] != 0) != set) {
        encoded.runs_.push_back(run);
        set = !set;
        run = 0;
      }
      ++run;
    }
  }
  encoded.runs_.push_back(run);
  return encoded;
}

cv::Mat RunLengthMask::decode(cv::Size size) const {
  cv::Mat mask(size, CV_8UC1, cv::Scalar(0));
  if (!any_set()) {
    return mask;
  }
  if (size != size_) {
    throw std::invalid_argument("RunLengthMask: decoded at another size than it was encoded");
  }
  auto* pixel = mask.ptr<std::uint8_t>();  // continuous: allocated here
  std::size_t at = 0;
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    if (i % 2 == 1) {
      std::fill(pixel + at, pixel + at + runs_[i], std::uint8_t{255});
    }
    at += runs_[i];
  }
  return mask;
}

}  // namespace stillslam
