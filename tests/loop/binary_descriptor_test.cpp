#include "stillslam/loop/binary_descriptor.hpp"

#include <random>

#include <gtest/gtest.h>

#include "stillslam/util/error.hpp"
#include "synthetic_descriptors.hpp"

namespace stillslam {
namespace {

TEST(BinaryDescriptor, HammingDistanceCountsDifferingBits) {
  std::mt19937_64 random(1);
  const auto a = test::random_descriptor(random);
  EXPECT_EQ(hamming_distance(a, a), 0);
  for (const int bits : {1, 7, 64, 200, 256}) {
    EXPECT_EQ(hamming_distance(a, test::flip_bits(a, bits, random)), bits);
  }
  BinaryDescriptor zeros;
  BinaryDescriptor ones{{~0ULL, ~0ULL, ~0ULL, ~0ULL}};
  EXPECT_EQ(hamming_distance(zeros, ones), 256);
}

TEST(BinaryDescriptor, MatRowsRoundTripByteForByte) {
  cv::Mat mat(5, 32, CV_8UC1);
  cv::randu(mat, 0, 256);
  const auto descriptors = descriptors_from_mat(mat);
  ASSERT_EQ(descriptors.size(), 5U);
  const cv::Mat back = descriptors_to_mat(descriptors);
  EXPECT_EQ(cv::norm(mat, back, cv::NORM_INF), 0.0);
  // The Hamming distance agrees with OpenCV's on the raw bytes.
  EXPECT_EQ(hamming_distance(descriptors[0], descriptors[3]),
            static_cast<int>(cv::norm(mat.row(0), mat.row(3), cv::NORM_HAMMING)));
}

TEST(BinaryDescriptor, RejectsOtherMatrixShapes) {
  EXPECT_TRUE(descriptors_from_mat(cv::Mat()).empty());
  EXPECT_THROW((void)descriptors_from_mat(cv::Mat(3, 32, CV_32FC1)), Error);
  EXPECT_THROW((void)descriptors_from_mat(cv::Mat(3, 64, CV_8UC1)), Error);
}

}  // namespace
}  // namespace stillslam
