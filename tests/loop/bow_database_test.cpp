#include "stillslam/loop/bow_database.hpp"

#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace stillslam {
namespace {

constexpr std::size_t kWords = 50;

BowVector random_bow(std::mt19937_64& random, int words) {
  std::vector<BowEntry> entries;
  for (int i = 0; i < words; ++i) {
    entries.push_back(
        {static_cast<WordId>(random() % kWords), static_cast<double>(1 + random() % 100)});
  }
  return BowVector::normalised(entries);
}

TEST(BowDatabase, QueryScoresAreL1ScoresBestFirst) {
  std::mt19937_64 random(5);
  BowDatabase database(kWords);
  std::vector<BowVector> stored;
  for (ImageId image = 0; image < 30; ++image) {
    stored.push_back(random_bow(random, 8));
    database.add(image * 10, stored.back());
  }
  EXPECT_EQ(database.size(), 30U);
  const auto query = random_bow(random, 8);
  const auto results = database.query(query, 100);
  ASSERT_FALSE(results.empty());
  std::size_t sharing = 0;
  for (ImageId image = 0; image < 30; ++image) {
    sharing += l1_score(query, stored[image]) > 0.0 ? 1 : 0;
  }
  EXPECT_EQ(results.size(), sharing);  // only images sharing a word are returned
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_NEAR(results[i].score, l1_score(query, stored[results[i].image / 10]), 1e-12);
    if (i > 0) {
      EXPECT_GE(results[i - 1].score, results[i].score);
    }
  }
  const auto top_three = database.query(query, 3);
  ASSERT_EQ(top_three.size(), 3U);
  EXPECT_EQ(top_three[0], results[0]);
  EXPECT_EQ(top_three[2], results[2]);
}

TEST(BowDatabase, AnImageFindsItselfWithScoreOne) {
  std::mt19937_64 random(6);
  BowDatabase database(kWords);
  std::vector<BowVector> stored;
  for (ImageId image = 0; image < 20; ++image) {
    stored.push_back(random_bow(random, 10));
    database.add(image, stored.back());
  }
  for (ImageId image = 0; image < 20; ++image) {
    const auto results = database.query(stored[image], 1);
    ASSERT_EQ(results.size(), 1U);
    EXPECT_EQ(results[0].image, image);
    EXPECT_NEAR(results[0].score, 1.0, 1e-12);
  }
}

TEST(BowDatabase, RemovedImagesAreNoLongerFound) {
  std::mt19937_64 random(7);
  BowDatabase database(kWords);
  const auto a = random_bow(random, 10);
  const auto b = random_bow(random, 10);
  database.add(1, a);
  database.add(2, b);
  EXPECT_TRUE(database.remove(1));
  EXPECT_FALSE(database.remove(1));
  EXPECT_FALSE(database.contains(1));
  EXPECT_EQ(database.find(1), nullptr);
  ASSERT_NE(database.find(2), nullptr);
  EXPECT_EQ(*database.find(2), b);
  for (const auto& result : database.query(a, 10)) {
    EXPECT_NE(result.image, 1U);
  }
  for (const auto& entry : a.entries()) {
    EXPECT_EQ(database.images_with_word(entry.word), b.weight_of(entry.word) > 0.0 ? 1U : 0U);
  }
  database.add(1, a);  // the id can be reused after removal
  EXPECT_EQ(database.query(a, 1).front().image, 1U);
  database.clear();
  EXPECT_EQ(database.size(), 0U);
  EXPECT_TRUE(database.query(a, 10).empty());
}

TEST(BowDatabase, AcceptFilterAndTies) {
  BowDatabase database(kWords);
  const auto bow = BowVector::normalised({{1, 1.0}, {2, 1.0}});
  for (const ImageId image : {9, 3, 7, 5}) {
    database.add(image, bow);
  }
  const auto all = database.query(bow, 10);
  ASSERT_EQ(all.size(), 4U);
  EXPECT_EQ(all[0].image, 3U);  // equal scores: lower id first
  EXPECT_EQ(all[3].image, 9U);
  const auto odd_above_four = database.query(bow, 10, [](ImageId image) { return image > 4; });
  ASSERT_EQ(odd_above_four.size(), 3U);
  EXPECT_EQ(odd_above_four[0].image, 5U);
  EXPECT_TRUE(database.query(BowVector{}, 10).empty());
}

TEST(BowDatabase, RejectsDuplicateIdsAndForeignWords) {
  BowDatabase database(kWords);
  database.add(1, BowVector::normalised({{1, 1.0}}));
  EXPECT_THROW(database.add(1, BowVector::normalised({{2, 1.0}})), std::invalid_argument);
  EXPECT_THROW(database.add(2, BowVector::normalised({{kWords, 1.0}})), std::invalid_argument);
  EXPECT_FALSE(database.contains(2));
  EXPECT_EQ(database.images_with_word(1), 1U);
}

}  // namespace
}  // namespace stillslam
