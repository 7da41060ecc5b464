#pragma once
// What each keyframe gave the dense map, kept beside it when Dense.writeMasks is on
// (`dense_masks/<timestamp>.png`), so dense_people_bench can say where the people's points that
// stayed came from: per pixel, whether tracking's dynamic mask had it and whether its depth was
// left out of the fusion (by that mask grown, the free-space check or any other dense-only
// removal). The file records the outcome, not the reasons, so it stays true whatever removes
// a pixel.
#include <cstdint>
#include <filesystem>

#include <opencv2/core.hpp>

namespace stillslam {

// Bits of a fusion mask pixel (CV_8UC1).
inline constexpr std::uint8_t kInTrackingMask = 1;  // tracking's dynamic mask (not grown)
inline constexpr std::uint8_t kLeftOut = 2;         // depth in range, not fused

// `dynamic_mask` (CV_8UC1, non-zero = moving, may be empty), the keyframe's `depth` as read and
// `fused_depth` as fused (both CV_32FC1, metres, 0 = none): a pixel is left out when it had a
// reading within `max_depth` and the fused depth has none.
[[nodiscard]] cv::Mat fusion_mask(const cv::Mat& dynamic_mask, const cv::Mat& depth,
                                  const cv::Mat& fused_depth, double max_depth);

// `run`/dense_masks/<timestamp, 6 decimals>.png, the name dynaug gives its masks.
[[nodiscard]] std::filesystem::path fusion_mask_file(const std::filesystem::path& run,
                                                     double timestamp);

// The fusion mask of the keyframe at `timestamp`, or an empty Mat when the run wrote none.
// Throws Error naming the file when it cannot be read or is not 8-bit single-channel.
[[nodiscard]] cv::Mat read_fusion_mask(const std::filesystem::path& run, double timestamp);

}  // namespace stillslam
