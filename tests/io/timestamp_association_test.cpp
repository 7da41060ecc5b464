// associate_timestamps() case by case, as associate.py decides them (tum_file_list_test.cpp
// compares it with a literal associate.py on random streams).
#include <gtest/gtest.h>

#include <vector>

#include "stillslam/io/tum_file_list.hpp"

namespace stillslam {
namespace {

using Pairs = std::vector<std::pair<std::size_t, std::size_t>>;

Pairs as_pairs(const std::vector<TimestampMatch>& matches) {
  Pairs pairs;
  for (const auto& match : matches) {
    pairs.emplace_back(match.first, match.second);
  }
  return pairs;
}

// All stamps below are exact binary fractions so the differences are exact too.
TEST(AssociateTimestamps, MatchesEachStampToItsClosestPartner) {
  const std::vector<double> first{1.0, 2.0, 3.0};
  const std::vector<double> second{0.9375, 2.0625, 2.9375, 5.0};
  EXPECT_EQ(as_pairs(associate_timestamps(first, second, 0.0, 0.125)),
            (Pairs{{0, 0}, {1, 1}, {2, 2}}));
}

TEST(AssociateTimestamps, MaxDifferenceIsAStrictBound) {
  const std::vector<double> first{1.0};
  EXPECT_TRUE(associate_timestamps(first, std::vector<double>{1.5}, 0.0, 0.5).empty());
  EXPECT_TRUE(associate_timestamps(first, std::vector<double>{0.5}, 0.0, 0.5).empty());
  EXPECT_EQ(as_pairs(associate_timestamps(first, std::vector<double>{1.4375}, 0.0, 0.5)),
            (Pairs{{0, 0}}));
}

TEST(AssociateTimestamps, EqualDifferencesGoToTheSmallerFirstStamp) {
  // (0.5, 1.0, 1.5) sorts before (0.5, 2.0, 1.5), as Python sorts the tuples.
  const std::vector<double> first{1.0, 2.0};
  const std::vector<double> second{1.5};
  EXPECT_EQ(as_pairs(associate_timestamps(first, second, 0.0, 1.0)), (Pairs{{0, 0}}));
}

TEST(AssociateTimestamps, EqualDifferencesWithTheSameFirstStampGoToTheSmallerSecondStamp) {
  const std::vector<double> first{1.0};
  const std::vector<double> second{0.5, 1.5};
  EXPECT_EQ(as_pairs(associate_timestamps(first, second, 0.0, 1.0)), (Pairs{{0, 0}}));
}

TEST(AssociateTimestamps, IsGreedyOnTheSmallestDifferenceNotAMaximumMatching) {
  // 1.0 <-> 0.625 (0.375) is taken first, which leaves 0.0 and 1.625 unmatched although
  // 0.0 <-> 0.625 and 1.0 <-> 1.625 (both 0.625) would pair everything.
  const std::vector<double> first{0.0, 1.0};
  const std::vector<double> second{0.625, 1.625};
  EXPECT_EQ(as_pairs(associate_timestamps(first, second, 0.0, 1.0)), (Pairs{{1, 0}}));
}

TEST(AssociateTimestamps, UsesEachStampAtMostOnceAndSortsByFirstStamp) {
  const std::vector<double> first{1.0, 1.25, 1.5, 1.75};
  const std::vector<double> second{1.125, 1.6875};
  // Candidates by difference: (1.75,1.6875) 0.0625, (1.5,1.6875) 0.1875 blocked,
  // (1.0,1.125) = (1.25,1.125) = 0.125 -> smaller first stamp wins.
  EXPECT_EQ(as_pairs(associate_timestamps(first, second, 0.0, 0.25)), (Pairs{{0, 0}, {3, 1}}));
}

TEST(AssociateTimestamps, OffsetIsAddedToTheSecondStamps) {
  const std::vector<double> first{10.0, 11.0};
  const std::vector<double> second{0.0, 1.0};
  EXPECT_TRUE(associate_timestamps(first, second, 0.0, 0.02).empty());
  EXPECT_EQ(as_pairs(associate_timestamps(first, second, 10.0, 0.02)), (Pairs{{0, 0}, {1, 1}}));
}

}  // namespace
}  // namespace stillslam
