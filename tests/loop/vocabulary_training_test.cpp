#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/util/error.hpp"
#include "synthetic_descriptors.hpp"

namespace stillslam {
namespace {

using ::testing::HasSubstr;

VocabularySettings small_settings(int branching, int depth, std::uint64_t seed = 1) {
  VocabularySettings settings;
  settings.branching = branching;
  settings.depth = depth;
  settings.seed = seed;
  return settings;
}

class ClusterRecovery : public ::testing::TestWithParam<std::uint64_t> {};

// 4 groups of 4 subclusters, k = 4, L = 2: the root's children must be the groups and the
// words the subclusters, one word per subcluster.
TEST_P(ClusterRecovery, TreeRecoversTwoLevelHierarchy) {
  const std::uint64_t seed = GetParam();
  const test::ClusterShape shape;
  const auto data = test::clustered_descriptors(shape, 100 + seed);
  const auto vocabulary =
      Vocabulary::train(test::as_images(data.descriptors, 10), small_settings(4, 2, seed));
  ASSERT_EQ(vocabulary.word_count(), 16U);
  ASSERT_EQ(vocabulary.tree().child_counts[0], 4U);

  std::map<int, std::set<WordId>> words_of_subcluster;
  std::map<WordId, std::set<int>> subclusters_of_word;
  std::map<int, std::set<NodeId>> top_nodes_of_group;
  for (std::size_t i = 0; i < data.descriptors.size(); ++i) {
    const auto found = vocabulary.lookup(data.descriptors[i], 1);
    words_of_subcluster[data.subcluster_of[i]].insert(found.word);
    subclusters_of_word[found.word].insert(data.subcluster_of[i]);
    top_nodes_of_group[data.subcluster_of[i] / shape.subclusters_per_group].insert(
        found.index_node);
  }
  for (const auto& [subcluster, words] : words_of_subcluster) {
    EXPECT_EQ(words.size(), 1U) << "subcluster " << subcluster << " is split";
  }
  for (const auto& [word, subclusters] : subclusters_of_word) {
    EXPECT_EQ(subclusters.size(), 1U) << "word " << word << " mixes subclusters";
  }
  std::set<NodeId> distinct_top_nodes;
  for (const auto& [group, nodes] : top_nodes_of_group) {
    EXPECT_EQ(nodes.size(), 1U) << "group " << group << " is split at the first level";
    distinct_top_nodes.insert(nodes.begin(), nodes.end());
  }
  EXPECT_EQ(distinct_top_nodes.size(), 4U);

  // Unseen descriptors near a subcluster centre land in that subcluster's word, and the
  // word's centre (the members' bitwise majority) is close to the true centre.
  std::mt19937_64 random(seed);
  for (std::size_t sub = 0; sub < data.subcluster_centres.size(); ++sub) {
    const WordId word = *words_of_subcluster[static_cast<int>(sub)].begin();
    EXPECT_EQ(vocabulary.word_of(test::flip_bits(data.subcluster_centres[sub], 2, random)), word);
    EXPECT_LE(hamming_distance(vocabulary.word_centre(word), data.subcluster_centres[sub]), 2);
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, ClusterRecovery, ::testing::Values(1, 2, 3, 4, 5));

TEST(VocabularyTraining, SameInputGivesIdenticalBytesWhateverTheThreadCount) {
  std::mt19937_64 random(11);
  std::vector<cv::Mat> images;
  for (int image = 0; image < 10; ++image) {
    images.push_back(test::random_descriptor_mat(1000, random));  // large enough to go parallel
  }
  const auto settings = small_settings(6, 3, 42);
  const std::string first = Vocabulary::train(images, settings).serialise();
  const std::string second = Vocabulary::train(images, settings).serialise();
  std::string single_thread;
  tbb::task_arena one_thread(1);
  one_thread.execute([&] { single_thread = Vocabulary::train(images, settings).serialise(); });
  EXPECT_EQ(first, second);
  EXPECT_EQ(first, single_thread);
  EXPECT_NE(first, Vocabulary::train(images, small_settings(6, 3, 43)).serialise());
}

TEST(VocabularyTraining, RespectsBranchingAndDepth) {
  std::mt19937_64 random(5);
  std::vector<cv::Mat> images;
  for (int image = 0; image < 4; ++image) {
    images.push_back(test::random_descriptor_mat(1000, random));
  }
  const auto vocabulary = Vocabulary::train(images, small_settings(5, 3));
  EXPECT_EQ(vocabulary.branching(), 5);
  EXPECT_EQ(vocabulary.depth(), 3);
  EXPECT_EQ(vocabulary.training_image_count(), 4U);
  // 4000 random descriptors fill the tree: every inner node has k children, every leaf is at L.
  EXPECT_EQ(vocabulary.word_count(), 125U);
  EXPECT_EQ(vocabulary.node_count(), 1U + 5U + 25U + 125U);
  for (WordId word = 0; word < vocabulary.word_count(); ++word) {
    EXPECT_EQ(vocabulary.node_depth(vocabulary.word_node(word)), 3);
  }
}

TEST(VocabularyTraining, FewDistinctDescriptorsGiveOneWordEach) {
  std::mt19937_64 random(8);
  const std::vector<BinaryDescriptor> distinct = {test::random_descriptor(random),
                                                  test::random_descriptor(random),
                                                  test::random_descriptor(random)};
  std::vector<BinaryDescriptor> repeated;
  for (int copy = 0; copy < 20; ++copy) {
    repeated.insert(repeated.end(), distinct.begin(), distinct.end());
  }
  const auto vocabulary = Vocabulary::train(test::as_images(repeated, 4), small_settings(10, 4));
  ASSERT_EQ(vocabulary.word_count(), 3U);
  std::set<WordId> words;
  for (const auto& descriptor : distinct) {
    const WordId word = vocabulary.word_of(descriptor);
    words.insert(word);
    EXPECT_EQ(vocabulary.word_centre(word), descriptor);
    EXPECT_EQ(vocabulary.node_depth(vocabulary.word_node(word)), 1);
  }
  EXPECT_EQ(words.size(), 3U);

  // A single distinct descriptor: the root is the only word.
  const auto single =
      Vocabulary::train({descriptors_to_mat({distinct[0], distinct[0]})}, small_settings(10, 4));
  EXPECT_EQ(single.word_count(), 1U);
  EXPECT_EQ(single.node_count(), 1U);
  EXPECT_EQ(single.word_of(distinct[1]), 0U);
}

// IDF = log(N / n_i): group g's descriptors appear in 8, 4, 2 and 1 of the 8 images.
TEST(VocabularyTraining, WordWeightsAreInverseDocumentFrequencies) {
  test::ClusterShape shape;
  shape.groups = 4;
  shape.subclusters_per_group = 1;
  const auto data = test::clustered_descriptors(shape, 21);
  const std::vector<int> images_with_group = {8, 4, 2, 1};
  std::vector<std::vector<BinaryDescriptor>> per_image(8);
  std::vector<std::size_t> seen_of_group(4, 0);
  for (std::size_t i = 0; i < data.descriptors.size(); ++i) {
    const auto group = static_cast<std::size_t>(data.subcluster_of[i]);
    const auto image = seen_of_group[group]++ % static_cast<std::size_t>(images_with_group[group]);
    per_image[image].push_back(data.descriptors[i]);
  }
  std::vector<cv::Mat> images;
  for (const auto& descriptors : per_image) {
    images.push_back(descriptors_to_mat(descriptors));
  }
  const auto vocabulary = Vocabulary::train(images, small_settings(4, 1));
  ASSERT_EQ(vocabulary.word_count(), 4U);
  for (std::size_t group = 0; group < 4; ++group) {
    const WordId word = vocabulary.word_of(data.subcluster_centres[group]);
    EXPECT_NEAR(vocabulary.word_weight(word), std::log(8.0 / images_with_group[group]), 1e-12)
        << "group " << group;
  }
}

TEST(VocabularyTraining, RejectsInvalidInput) {
  std::mt19937_64 random(2);
  const std::vector<cv::Mat> images = {test::random_descriptor_mat(50, random)};
  auto message_of = [&](const std::vector<cv::Mat>& input, const VocabularySettings& settings) {
    try {
      (void)Vocabulary::train(input, settings);
    } catch (const Error& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message_of(images, small_settings(1, 3)), HasSubstr("branching"));
  EXPECT_THAT(message_of(images, small_settings(10, 0)), HasSubstr("depth"));
  EXPECT_THAT(message_of(images, small_settings(10, 10)), HasSubstr("2^32"));
  auto no_iterations = small_settings(4, 2);
  no_iterations.max_iterations = 0;
  EXPECT_THAT(message_of(images, no_iterations), HasSubstr("max_iterations"));
  EXPECT_THAT(message_of({cv::Mat(), cv::Mat()}, small_settings(4, 2)),
              HasSubstr("no descriptors"));
  EXPECT_THAT(message_of({images[0], cv::Mat(4, 32, CV_32FC1)}, small_settings(4, 2)),
              HasSubstr("image 1"));
}

}  // namespace
}  // namespace stillslam
