#include "stillslam/loop/binary_descriptor.hpp"

#include <cstring>
#include <string>

#include "stillslam/util/error.hpp"

namespace stillslam {

BinaryDescriptor BinaryDescriptor::from_bytes(const std::uint8_t* bytes) {
  BinaryDescriptor descriptor;
  std::memcpy(descriptor.words.data(), bytes, kBinaryDescriptorBytes);
  return descriptor;
}

void BinaryDescriptor::to_bytes(std::uint8_t* bytes) const {
  std::memcpy(bytes, words.data(), kBinaryDescriptorBytes);
}

std::vector<BinaryDescriptor> descriptors_from_mat(const cv::Mat& descriptors) {
  if (descriptors.empty()) {
    return {};
  }
  if (descriptors.type() != CV_8UC1 || descriptors.cols != kBinaryDescriptorBytes) {
    throw Error("binary descriptors must be a CV_8UC1 matrix with " +
                std::to_string(kBinaryDescriptorBytes) + " columns, got type " +
                std::to_string(descriptors.type()) + " with " + std::to_string(descriptors.cols) +
                " columns");
  }
  std::vector<BinaryDescriptor> result;
  result.reserve(static_cast<std::size_t>(descriptors.rows));
  for (int row = 0; row < descriptors.rows; ++row) {
    result.push_back(BinaryDescriptor::from_bytes(descriptors.ptr<std::uint8_t>(row)));
  }
  return result;
}

cv::Mat descriptors_to_mat(const std::vector<BinaryDescriptor>& descriptors) {
  cv::Mat result(static_cast<int>(descriptors.size()), kBinaryDescriptorBytes, CV_8UC1);
  for (int row = 0; row < result.rows; ++row) {
    descriptors[static_cast<std::size_t>(row)].to_bytes(result.ptr<std::uint8_t>(row));
  }
  return result;
}

}  // namespace stillslam
