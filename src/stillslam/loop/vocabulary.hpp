#pragma once
// A hierarchical bag-of-words vocabulary for 256-bit binary descriptors (Nister & Stewenius
// 2006; Galvez-Lopez & Tardos 2012): a k-medians tree of depth L whose leaves are the words,
// each weighted by its inverse document frequency over the training images.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/loop/binary_descriptor.hpp"
#include "stillslam/loop/bow_vector.hpp"
#include "stillslam/loop/vocabulary_settings.hpp"

namespace stillslam {

// The tree in breadth-first order: node 0 is the root, and the children of a node are
// consecutive and come after every node of the node's own level. That order is all the file
// needs to store (one child count per node), and it keeps siblings adjacent in memory.
struct VocabularyTree {
  int branching = 0;
  int depth = 0;
  std::vector<BinaryDescriptor> centres;    // per node; the root's is unused (all zero)
  std::vector<std::uint32_t> child_counts;  // per node; 0 for a leaf (= a word)
};

// Where one descriptor lands: its word, the word's node, and the node `levels_up` levels above
// the leaves on its path (the direct-index node).
struct WordLookup {
  WordId word = 0;
  NodeId word_node = 0;
  NodeId index_node = 0;
};

struct BowTransform {
  BowVector bow;
  FeatureVector features;
};

class Vocabulary {
 public:
  // ORB-SLAM2 builds its direct index 4 levels above the leaves of its 6-level vocabulary, i.e.
  // at depth 2; for our 5-level default the same depth is 3 levels up.
  static constexpr int kDefaultLevelsUp = 3;

  // Word ids are given to the leaves in node order. `word_weights` has one IDF weight per word.
  // Throws std::invalid_argument when the tree is malformed or the weights do not match it.
  Vocabulary(VocabularyTree tree, std::vector<double> word_weights,
             std::uint64_t training_image_count);

  // Hierarchical k-medians with k-means++ seeding (see vocabulary_training.cpp); IDF weights
  // log(N / n_i) over the N training images that have descriptors. Each matrix holds one image's
  // descriptors (CV_8UC1, 32 columns). Deterministic: the same input and settings give the same
  // vocabulary, byte for byte once saved. Throws stillslam::Error for invalid settings, a matrix
  // of the wrong type, or no descriptors at all.
  static Vocabulary train(const std::vector<cv::Mat>& per_image_descriptors,
                          const VocabularySettings& settings);

  // Binary file, format in vocabulary_file.cpp. Throws stillslam::Error naming the file when it
  // is missing, unreadable, truncated, has another magic or version, or fails its checksum.
  static Vocabulary load(const std::filesystem::path& file);
  void save(const std::filesystem::path& file) const;  // atomic
  [[nodiscard]] std::string serialise() const;         // the file's bytes
  static Vocabulary deserialise(const std::string& bytes, const std::filesystem::path& source);

  [[nodiscard]] int branching() const { return tree_.branching; }
  [[nodiscard]] int depth() const { return tree_.depth; }
  [[nodiscard]] std::size_t node_count() const { return tree_.child_counts.size(); }
  [[nodiscard]] std::size_t word_count() const { return word_nodes_.size(); }
  [[nodiscard]] std::uint64_t training_image_count() const { return training_image_count_; }
  [[nodiscard]] const VocabularyTree& tree() const { return tree_; }
  [[nodiscard]] double word_weight(WordId word) const { return word_weights_.at(word); }
  [[nodiscard]] NodeId word_node(WordId word) const { return word_nodes_.at(word); }
  [[nodiscard]] const BinaryDescriptor& word_centre(WordId word) const {
    return tree_.centres[word_nodes_.at(word)];
  }
  [[nodiscard]] int node_depth(NodeId node) const { return node_depths_.at(node); }

  // Descends from the root to the closest child at every level (ties: the first child).
  [[nodiscard]] WordLookup lookup(const BinaryDescriptor& descriptor,
                                  int levels_up = kDefaultLevelsUp) const;
  [[nodiscard]] WordId word_of(const BinaryDescriptor& descriptor) const {
    return lookup(descriptor, 0).word;
  }

  // TF-IDF bag of words of one image's descriptors (rows of a CV_8UC1 matrix with 32 columns),
  // L1-normalised. An empty matrix gives an empty vector.
  [[nodiscard]] BowVector transform(const cv::Mat& descriptors) const;
  // The same, plus the direct index at `levels_up` levels above the leaves (0 = the words
  // themselves; >= depth() = the root, i.e. one bucket).
  [[nodiscard]] BowTransform transform(const cv::Mat& descriptors, int levels_up) const;

 private:
  [[nodiscard]] BowVector bag_of_words(const std::vector<WordId>& words) const;

  VocabularyTree tree_;
  std::vector<double> word_weights_;
  std::uint64_t training_image_count_ = 0;
  // Derived from the tree.
  std::vector<std::uint32_t> first_children_;
  std::vector<std::uint8_t> node_depths_;
  std::vector<WordId> node_words_;  // per node; only leaves' entries are meaningful
  std::vector<NodeId> word_nodes_;
};

}  // namespace stillslam
