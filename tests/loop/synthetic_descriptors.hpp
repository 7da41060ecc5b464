#pragma once
// Synthetic binary descriptors for vocabulary tests: random ones, and a two-level cluster
// hierarchy whose true structure the tree should recover.
#include <cstdint>
#include <random>
#include <set>
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/loop/binary_descriptor.hpp"

namespace stillslam::test {

inline BinaryDescriptor random_descriptor(std::mt19937_64& random) {
  return BinaryDescriptor{{random(), random(), random(), random()}};
}

// `descriptor` with exactly `bits` distinct bits flipped.
inline BinaryDescriptor flip_bits(const BinaryDescriptor& descriptor, int bits,
                                  std::mt19937_64& random) {
  std::set<int> chosen;
  while (static_cast<int>(chosen.size()) < bits) {
    chosen.insert(static_cast<int>(random() % 256));
  }
  BinaryDescriptor result = descriptor;
  for (const int bit : chosen) {
    result.words[static_cast<std::size_t>(bit / 64)] ^= std::uint64_t{1} << (bit % 64);
  }
  return result;
}

inline cv::Mat random_descriptor_mat(int rows, std::mt19937_64& random) {
  std::vector<BinaryDescriptor> descriptors;
  for (int i = 0; i < rows; ++i) {
    descriptors.push_back(random_descriptor(random));
  }
  return descriptors_to_mat(descriptors);
}

// groups x subclusters_per_group leaf clusters: group centres are random (about 128 bits
// apart), subcluster centres lie `subcluster_spread` bits from their group centre, members
// `member_spread` bits from their subcluster centre.
struct ClusteredDescriptors {
  std::vector<BinaryDescriptor> subcluster_centres;
  std::vector<BinaryDescriptor> descriptors;
  std::vector<int> subcluster_of;  // per descriptor
};

struct ClusterShape {
  int groups = 4;
  int subclusters_per_group = 4;
  int members_per_subcluster = 30;
  int subcluster_spread = 12;
  int member_spread = 2;
};

inline ClusteredDescriptors clustered_descriptors(const ClusterShape& shape, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  ClusteredDescriptors result;
  for (int group = 0; group < shape.groups; ++group) {
    const auto group_centre = random_descriptor(random);
    for (int sub = 0; sub < shape.subclusters_per_group; ++sub) {
      result.subcluster_centres.push_back(flip_bits(group_centre, shape.subcluster_spread, random));
    }
  }
  for (int member = 0; member < shape.members_per_subcluster; ++member) {
    for (std::size_t sub = 0; sub < result.subcluster_centres.size(); ++sub) {
      result.descriptors.push_back(
          flip_bits(result.subcluster_centres[sub], shape.member_spread, random));
      result.subcluster_of.push_back(static_cast<int>(sub));
    }
  }
  return result;
}

// Splits descriptors into `images` matrices round-robin, as if each image saw every cluster.
inline std::vector<cv::Mat> as_images(const std::vector<BinaryDescriptor>& descriptors,
                                      int images) {
  std::vector<std::vector<BinaryDescriptor>> split(static_cast<std::size_t>(images));
  for (std::size_t i = 0; i < descriptors.size(); ++i) {
    split[i % split.size()].push_back(descriptors[i]);
  }
  std::vector<cv::Mat> result;
  for (const auto& image : split) {
    result.push_back(descriptors_to_mat(image));
  }
  return result;
}

}  // namespace stillslam::test
