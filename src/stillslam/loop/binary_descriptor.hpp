#pragma once
// 256-bit binary descriptors (ORB's 32 bytes) held as four 64-bit words, so that the Hamming
// distance is four XORs and four popcounts.
#include <array>
#include <bit>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace stillslam {

inline constexpr int kBinaryDescriptorBytes = 32;

struct BinaryDescriptor {
  std::array<std::uint64_t, 4> words{};

  // The bytes are copied as they are (memcpy both ways), so the byte order of a cv::Mat row and of
  // a vocabulary file is preserved on any host; the Hamming distance does not depend on it.
  static BinaryDescriptor from_bytes(const std::uint8_t* bytes);
  void to_bytes(std::uint8_t* bytes) const;

  friend bool operator==(const BinaryDescriptor&, const BinaryDescriptor&) = default;
  friend auto operator<=>(const BinaryDescriptor&, const BinaryDescriptor&) = default;
};

inline int hamming_distance(const BinaryDescriptor& a, const BinaryDescriptor& b) {
  return std::popcount(a.words[0] ^ b.words[0]) + std::popcount(a.words[1] ^ b.words[1]) +
         std::popcount(a.words[2] ^ b.words[2]) + std::popcount(a.words[3] ^ b.words[3]);
}

// Rows of a CV_8UC1 matrix with 32 columns (what cv::ORB and our extractor return); an empty
// matrix gives no descriptors. Throws stillslam::Error for any other type or width.
std::vector<BinaryDescriptor> descriptors_from_mat(const cv::Mat& descriptors);

// The inverse, for handing descriptors back to OpenCV-style code.
cv::Mat descriptors_to_mat(const std::vector<BinaryDescriptor>& descriptors);

}  // namespace stillslam
