#include "stillslam/dense/fusion_masks.hpp"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include "stillslam/util/error.hpp"

namespace stillslam {

cv::Mat fusion_mask(const cv::Mat& dynamic_mask, const cv::Mat& depth, const cv::Mat& fused_depth,
                    double max_depth) {
  cv::Mat mask(depth.size(), CV_8UC1, cv::Scalar(0));
  if (!dynamic_mask.empty()) {
    mask.setTo(kInTrackingMask, dynamic_mask);
  }
  const auto range = static_cast<float>(max_depth);
  const cv::Mat left_out = (depth > 0.0F) & (depth <= range) & ~(fused_depth > 0.0F);
  cv::Mat bits;
  cv::bitwise_or(mask, cv::Scalar(kLeftOut), bits, left_out);
  bits.copyTo(mask, left_out);
  return mask;
}

std::filesystem::path fusion_mask_file(const std::filesystem::path& run, double timestamp) {
  return run / "dense_masks" / fmt::format("{:.6f}.png", timestamp);
}

cv::Mat read_fusion_mask(const std::filesystem::path& run, double timestamp) {
  const std::filesystem::path file = fusion_mask_file(run, timestamp);
  if (!std::filesystem::exists(file)) {
    return {};
  }
  cv::Mat mask = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (mask.empty() || mask.type() != CV_8UC1) {
    throw Error(file, "is not an 8-bit single-channel fusion mask (dense_masks/ of a run)");
  }
  return mask;
}

}  // namespace stillslam
