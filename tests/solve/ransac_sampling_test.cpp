#include "stillslam/solve/ransac_sampling.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace stillslam::solve {
namespace {

TEST(RansacSampling, DrawsDistinctIndicesInRange) {
  std::mt19937 rng(kDefaultRansacSeed);
  std::vector<std::size_t> sample;
  for (int trial = 0; trial < 1000; ++trial) {
    draw_distinct_indices(rng, 9, 8, sample);
    ASSERT_EQ(sample.size(), 8U);
    EXPECT_EQ(std::set<std::size_t>(sample.begin(), sample.end()).size(), 8U);
    EXPECT_TRUE(std::all_of(sample.begin(), sample.end(), [](std::size_t i) { return i < 9; }));
  }
}

TEST(RansacSampling, SameSeedSameSamples) {
  std::mt19937 first(7);
  std::mt19937 second(7);
  std::vector<std::size_t> a;
  std::vector<std::size_t> b;
  for (int trial = 0; trial < 100; ++trial) {
    draw_distinct_indices(first, 1000, 4, a);
    draw_distinct_indices(second, 1000, 4, b);
    EXPECT_EQ(a, b);
  }
}

TEST(RansacSampling, UniformIndexCoversEveryValueEvenly) {
  std::mt19937 rng(3);
  std::vector<int> counts(7, 0);
  const int draws = 70000;
  for (int i = 0; i < draws; ++i) {
    ++counts[uniform_index(rng, counts.size())];
  }
  for (const int count : counts) {
    // Binomial(70000, 1/7): mean 10000, sd ~93; 6 sd either side.
    EXPECT_NEAR(count, 10000, 560);
  }
}

TEST(RansacSampling, RequiredIterationsFollowsTheFormula) {
  // w = 0.5, s = 4, p = 0.99: log(0.01) / log(1 - 1/16) = 71.36 -> 72.
  EXPECT_EQ(required_ransac_iterations(0.5, 4, 0.99, 300), 72);
  EXPECT_EQ(required_ransac_iterations(1.0, 8, 0.99, 300), 1);
  EXPECT_EQ(required_ransac_iterations(0.0, 8, 0.99, 300), 300);
  EXPECT_EQ(required_ransac_iterations(0.1, 8, 0.99, 300), 300);  // capped
}

}  // namespace
}  // namespace stillslam::solve
