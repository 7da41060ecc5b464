#pragma once
// The most representative of a landmark's observed 256-bit descriptors (ORB or LBD, 32 bytes):
// the one with the least median Hamming distance to the others (ORB-SLAM's
// ComputeDistinctiveDescriptors), for points and lines alike.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace stillslam {

// 1 x 32 CV_8U; empty when `descriptors` is.
[[nodiscard]] cv::Mat distinctive_descriptor(const std::vector<const std::uint8_t*>& descriptors);

}  // namespace stillslam
