#include "stillslam/loop/bow_vector.hpp"

#include <cmath>
#include <map>
#include <random>

#include <gtest/gtest.h>

namespace stillslam {
namespace {

TEST(BowVector, NormalisedSumsRepeatedWordsDropsZerosAndAddsUpToOne) {
  const auto bow = BowVector::normalised({{7, 1.0}, {3, 2.0}, {7, 1.0}, {5, 0.0}, {9, -1.0}});
  ASSERT_EQ(bow.size(), 2U);
  EXPECT_EQ(bow.entries()[0].word, 3U);
  EXPECT_EQ(bow.entries()[1].word, 7U);
  EXPECT_DOUBLE_EQ(bow.weight_of(3), 0.5);
  EXPECT_DOUBLE_EQ(bow.weight_of(7), 0.5);
  EXPECT_EQ(bow.weight_of(5), 0.0);
  EXPECT_EQ(bow.weight_of(100), 0.0);
}

TEST(BowVector, EmptyInputGivesEmptyVector) {
  EXPECT_TRUE(BowVector::normalised({}).empty());
  EXPECT_TRUE(BowVector::normalised({{1, 0.0}}).empty());
}

TEST(L1Score, IdenticalVectorsScoreOne) {
  const auto bow = BowVector::normalised({{1, 0.3}, {4, 1.7}, {8, 0.25}, {9, 3.0}});
  EXPECT_NEAR(l1_score(bow, bow), 1.0, 1e-12);
}

TEST(L1Score, DisjointWordsScoreZero) {
  const auto a = BowVector::normalised({{1, 1.0}, {3, 2.0}});
  const auto b = BowVector::normalised({{2, 1.0}, {4, 5.0}});
  EXPECT_EQ(l1_score(a, b), 0.0);
  EXPECT_EQ(l1_score(a, BowVector{}), 0.0);
}

TEST(L1Score, KnownValues) {
  // 1 - 1/2 (|0.5 - 0| + |0.5 - 0.5| + |0 - 0.5|) = 0.5
  EXPECT_NEAR(l1_score(BowVector::normalised({{1, 0.5}, {2, 0.5}}),
                       BowVector::normalised({{2, 0.5}, {3, 0.5}})),
              0.5, 1e-12);
  // 1 - 1/2 (|0.2 - 0.6| + |0.8 - 0.4|) = 0.6
  EXPECT_NEAR(l1_score(BowVector::normalised({{1, 0.2}, {2, 0.8}}),
                       BowVector::normalised({{1, 0.6}, {2, 0.4}})),
              0.6, 1e-12);
}

TEST(L1Score, EqualsOneMinusHalfTheL1DistanceAndIsSymmetric) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> weight(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<BowEntry> a_entries;
    std::vector<BowEntry> b_entries;
    for (WordId word = 0; word < 40; ++word) {
      if (random() % 2 == 0) {
        a_entries.push_back({word, weight(random)});
      }
      if (random() % 3 == 0) {
        b_entries.push_back({word, weight(random)});
      }
    }
    const auto a = BowVector::normalised(a_entries);
    const auto b = BowVector::normalised(b_entries);
    double distance = 0.0;
    for (WordId word = 0; word < 40; ++word) {
      distance += std::abs(a.weight_of(word) - b.weight_of(word));
    }
    EXPECT_NEAR(l1_score(a, b), 1.0 - 0.5 * distance, 1e-12);
    EXPECT_DOUBLE_EQ(l1_score(a, b), l1_score(b, a));
  }
}

TEST(FeatureVector, GroupsFeaturesByNodeInOrder) {
  const auto features = FeatureVector::from_assignments({{5, 2}, {1, 0}, {5, 1}, {9, 3}, {1, 4}});
  ASSERT_EQ(features.size(), 3U);
  EXPECT_EQ(features.entries()[0], (FeatureVectorEntry{1, {0, 4}}));
  EXPECT_EQ(features.entries()[1], (FeatureVectorEntry{5, {1, 2}}));
  EXPECT_EQ(features.entries()[2], (FeatureVectorEntry{9, {3}}));
  const auto at_five = features.features_at(5);
  EXPECT_EQ(std::vector<std::uint32_t>(at_five.begin(), at_five.end()),
            (std::vector<std::uint32_t>{1, 2}));
  EXPECT_TRUE(features.features_at(4).empty());
}

}  // namespace
}  // namespace stillslam
