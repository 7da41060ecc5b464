#include "stillslam/loop/vocabulary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace stillslam {
namespace {

// Node depths are kept in a byte; nothing near this deep is useful (k^L words).
constexpr int kMaxDepth = 32;

[[noreturn]] void malformed(const std::string& problem) {
  throw std::invalid_argument("malformed vocabulary: " + problem);
}

}  // namespace

Vocabulary::Vocabulary(VocabularyTree tree, std::vector<double> word_weights,
                       std::uint64_t training_image_count)
    : tree_(std::move(tree)),
      word_weights_(std::move(word_weights)),
      training_image_count_(training_image_count) {
  if (tree_.branching < 2) {
    malformed("branching factor " + std::to_string(tree_.branching) + " is below 2");
  }
  if (tree_.depth < 1 || tree_.depth > kMaxDepth) {
    malformed("depth " + std::to_string(tree_.depth) + " is outside [1, " +
              std::to_string(kMaxDepth) + "]");
  }
  const std::size_t nodes = tree_.child_counts.size();
  if (nodes == 0 || tree_.centres.size() != nodes) {
    malformed("node count " + std::to_string(nodes) + " with " +
              std::to_string(tree_.centres.size()) + " centres");
  }
  if (nodes > std::numeric_limits<NodeId>::max()) {
    malformed("too many nodes");
  }
  first_children_.resize(nodes);
  node_depths_.assign(nodes, 0);
  node_words_.assign(nodes, 0);
  // Breadth-first layout: node i's children start where the previous nodes' children end. Every
  // node but the root must already have been claimed as a child when it is reached.
  std::size_t next_child = 1;
  for (std::size_t node = 0; node < nodes; ++node) {
    if (node > 0 && node >= next_child) {
      malformed("node " + std::to_string(node) + " has no parent");
    }
    const auto children = tree_.child_counts[node];
    if (children > static_cast<std::uint32_t>(tree_.branching)) {
      malformed("node " + std::to_string(node) + " has " + std::to_string(children) +
                " children, more than the branching factor " + std::to_string(tree_.branching));
    }
    if (children > 0 && node_depths_[node] >= tree_.depth) {
      malformed("node " + std::to_string(node) + " has children below the last level");
    }
    if (next_child + children > nodes) {
      malformed("node " + std::to_string(node) + " claims children beyond the last node");
    }
    first_children_[node] = static_cast<std::uint32_t>(next_child);
    for (std::size_t child = next_child; child < next_child + children; ++child) {
      node_depths_[child] = static_cast<std::uint8_t>(node_depths_[node] + 1);
    }
    next_child += children;
    if (children == 0) {
      node_words_[node] = static_cast<WordId>(word_nodes_.size());
      word_nodes_.push_back(static_cast<NodeId>(node));
    }
  }
  if (next_child != nodes) {
    malformed("child counts add up to " + std::to_string(next_child - 1) + " children for " +
              std::to_string(nodes) + " nodes");
  }
  if (word_weights_.size() != word_nodes_.size()) {
    malformed(std::to_string(word_weights_.size()) + " word weights for " +
              std::to_string(word_nodes_.size()) + " words");
  }
  for (std::size_t word = 0; word < word_weights_.size(); ++word) {
    if (!std::isfinite(word_weights_[word]) || word_weights_[word] < 0.0) {
      malformed("word " + std::to_string(word) + " has weight " +
                std::to_string(word_weights_[word]));
    }
  }
}

WordLookup Vocabulary::lookup(const BinaryDescriptor& descriptor, int levels_up) const {
  if (levels_up < 0) {
    throw std::invalid_argument("Vocabulary::lookup: levels_up must not be negative");
  }
  const int index_depth = std::max(0, tree_.depth - levels_up);
  NodeId node = 0;
  NodeId index_node = 0;
  while (tree_.child_counts[node] > 0) {
    if (node_depths_[node] == index_depth) {
      index_node = node;
    }
    const NodeId first = first_children_[node];
    const NodeId end = first + tree_.child_counts[node];
    NodeId best = first;
    int best_distance = hamming_distance(descriptor, tree_.centres[first]);
    for (NodeId child = first + 1; child < end; ++child) {
      const int distance = hamming_distance(descriptor, tree_.centres[child]);
      if (distance < best_distance) {
        best_distance = distance;
        best = child;
      }
    }
    node = best;
  }
  // A leaf above the index level (a branch that stopped early) is its own index node.
  if (node_depths_[node] <= index_depth) {
    index_node = node;
  }
  return {node_words_[node], node, index_node};
}

BowVector Vocabulary::bag_of_words(const std::vector<WordId>& words) const {
  // TF-IDF: each occurrence adds the word's IDF; the L1 normalisation then divides by the
  // image's feature count, which turns the counts into term frequencies.
  std::vector<BowEntry> entries;
  entries.reserve(words.size());
  for (const WordId word : words) {
    entries.push_back({word, word_weights_[word]});
  }
  return BowVector::normalised(std::move(entries));
}

BowVector Vocabulary::transform(const cv::Mat& descriptors) const {
  const auto binary = descriptors_from_mat(descriptors);
  std::vector<WordId> words;
  words.reserve(binary.size());
  for (const auto& descriptor : binary) {
    words.push_back(lookup(descriptor, 0).word);
  }
  return bag_of_words(words);
}

BowTransform Vocabulary::transform(const cv::Mat& descriptors, int levels_up) const {
  const auto binary = descriptors_from_mat(descriptors);
  std::vector<WordId> words;
  words.reserve(binary.size());
  std::vector<std::pair<NodeId, std::uint32_t>> index;
  index.reserve(binary.size());
  for (std::size_t feature = 0; feature < binary.size(); ++feature) {
    const auto found = lookup(binary[feature], levels_up);
    words.push_back(found.word);
    index.emplace_back(found.index_node, static_cast<std::uint32_t>(feature));
  }
  return {bag_of_words(words), FeatureVector::from_assignments(std::move(index))};
}

}  // namespace stillslam
