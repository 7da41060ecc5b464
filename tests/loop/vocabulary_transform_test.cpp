#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "stillslam/loop/vocabulary.hpp"
#include "synthetic_descriptors.hpp"

namespace stillslam {
namespace {

class VocabularyTransform : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::mt19937_64 random(17);
    std::vector<cv::Mat> images;
    for (int image = 0; image < 6; ++image) {
      images.push_back(test::random_descriptor_mat(800, random));
    }
    VocabularySettings settings;
    settings.branching = 4;
    settings.depth = 4;
    vocabulary_ = std::make_unique<Vocabulary>(Vocabulary::train(images, settings));
  }
  static void TearDownTestSuite() { vocabulary_.reset(); }

  static std::unique_ptr<Vocabulary> vocabulary_;
};

std::unique_ptr<Vocabulary> VocabularyTransform::vocabulary_;

TEST_F(VocabularyTransform, BowVectorIsTfIdfOfTheWordsL1Normalised) {
  std::mt19937_64 random(99);
  const cv::Mat descriptors = test::random_descriptor_mat(300, random);
  const auto bow = vocabulary_->transform(descriptors);

  std::map<WordId, double> expected;  // count x IDF
  double total = 0.0;
  for (const auto& descriptor : descriptors_from_mat(descriptors)) {
    const WordId word = vocabulary_->word_of(descriptor);
    expected[word] += vocabulary_->word_weight(word);
    total += vocabulary_->word_weight(word);
  }
  std::erase_if(expected, [](const auto& entry) { return entry.second <= 0.0; });
  ASSERT_EQ(bow.size(), expected.size());
  double sum = 0.0;
  for (const auto& entry : bow.entries()) {
    EXPECT_NEAR(entry.weight, expected[entry.word] / total, 1e-12);
    sum += entry.weight;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(l1_score(bow, vocabulary_->transform(descriptors)), 1.0, 1e-12);
}

TEST_F(VocabularyTransform, FeatureVectorIndexesEveryFeatureOnceAtTheRequestedLevel) {
  std::mt19937_64 random(7);
  const cv::Mat descriptors = test::random_descriptor_mat(200, random);
  const auto binary = descriptors_from_mat(descriptors);
  for (int levels_up = 0; levels_up <= 5; ++levels_up) {
    const auto result = vocabulary_->transform(descriptors, levels_up);
    EXPECT_EQ(result.bow, vocabulary_->transform(descriptors));
    std::set<std::uint32_t> seen;
    for (const auto& entry : result.features.entries()) {
      // The tree is full (random data), so every index node is exactly levels_up above a leaf.
      EXPECT_EQ(vocabulary_->node_depth(entry.node), std::max(0, 4 - levels_up));
      for (const auto feature : entry.features) {
        EXPECT_TRUE(seen.insert(feature).second) << "feature " << feature << " indexed twice";
        const auto found = vocabulary_->lookup(binary[feature], levels_up);
        EXPECT_EQ(found.index_node, entry.node);
        if (levels_up == 0) {
          EXPECT_EQ(entry.node, vocabulary_->word_node(found.word));
        }
      }
    }
    EXPECT_EQ(seen.size(), binary.size());
    if (levels_up >= 4) {
      ASSERT_EQ(result.features.size(), 1U);
      EXPECT_EQ(result.features.entries()[0].node, 0U);
    }
  }
}

TEST_F(VocabularyTransform, EmptyDescriptorsGiveEmptyVectors) {
  EXPECT_TRUE(vocabulary_->transform(cv::Mat()).empty());
  const auto result = vocabulary_->transform(cv::Mat(), 2);
  EXPECT_TRUE(result.bow.empty());
  EXPECT_TRUE(result.features.empty());
}

TEST_F(VocabularyTransform, LookupPicksTheClosestChildAtEveryLevel) {
  std::mt19937_64 random(23);
  const auto& tree = vocabulary_->tree();
  for (int trial = 0; trial < 50; ++trial) {
    const auto descriptor = test::random_descriptor(random);
    // Walk the same path by brute force over each level's siblings.
    NodeId node = 0;
    NodeId first_child = 1;
    std::vector<NodeId> first_children(tree.child_counts.size());
    for (std::size_t i = 0; i < tree.child_counts.size(); ++i) {
      first_children[i] = first_child;
      first_child += tree.child_counts[i];
    }
    while (tree.child_counts[node] > 0) {
      NodeId best = first_children[node];
      for (NodeId child = best; child < first_children[node] + tree.child_counts[node]; ++child) {
        if (hamming_distance(descriptor, tree.centres[child]) <
            hamming_distance(descriptor, tree.centres[best])) {
          best = child;
        }
      }
      node = best;
    }
    EXPECT_EQ(vocabulary_->lookup(descriptor, 0).word_node, node);
  }
}

}  // namespace
}  // namespace stillslam
