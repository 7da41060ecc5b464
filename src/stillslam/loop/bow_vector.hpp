#pragma once
// What a vocabulary makes of one image: a bag-of-words vector (word -> weight, L1-normalised)
// for place recognition, and a feature vector (direct index: vocabulary node -> the image's
// feature indices under it) that restricts descriptor matching to features sharing a node.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace stillslam {

using WordId = std::uint32_t;
using NodeId = std::uint32_t;

struct BowEntry {
  WordId word = 0;
  double weight = 0.0;

  friend bool operator==(const BowEntry&, const BowEntry&) = default;
};

class BowVector {
 public:
  BowVector() = default;

  // Sums the weights of repeated words, drops words whose total is not positive and scales the
  // rest so that they add up to 1 (the L1 normalisation the L1 score assumes).
  static BowVector normalised(std::vector<BowEntry> entries);

  // Sorted by word, each word once, weights positive and adding up to 1 (or empty).
  [[nodiscard]] const std::vector<BowEntry>& entries() const { return entries_; }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] bool empty() const { return entries_.empty(); }
  // 0 for a word the image does not have.
  [[nodiscard]] double weight_of(WordId word) const;

  friend bool operator==(const BowVector&, const BowVector&) = default;

 private:
  std::vector<BowEntry> entries_;
};

// DBoW2's L1 score of two L1-normalised vectors (Nister & Stewenius 2006; Galvez-Lopez & Tardos
// 2012, eq. 2): s = 1 - 1/2 |v1 - v2|_1, in [0, 1]; 1 for identical vectors, 0 for disjoint words.
// Evaluated over the common words only, since |a - b| = |a| + |b| for a word in one vector only:
// s = 1/2 sum_common (|a| + |b| - |a - b|).
double l1_score(const BowVector& a, const BowVector& b);

// The same per-word term, shared with the inverted-file database so both give the same number.
inline double l1_score_term(double a, double b) {
  const double difference = a - b;
  return 0.5 * ((a < 0 ? -a : a) + (b < 0 ? -b : b) - (difference < 0 ? -difference : difference));
}

struct FeatureVectorEntry {
  NodeId node = 0;
  std::vector<std::uint32_t> features;  // indices into the image's descriptor rows, ascending

  friend bool operator==(const FeatureVectorEntry&, const FeatureVectorEntry&) = default;
};

class FeatureVector {
 public:
  FeatureVector() = default;

  // From one (node, feature index) pair per feature, in any order.
  static FeatureVector from_assignments(std::vector<std::pair<NodeId, std::uint32_t>> assignments);

  // Sorted by node, each node once, so two images' entries can be walked side by side.
  [[nodiscard]] const std::vector<FeatureVectorEntry>& entries() const { return entries_; }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] bool empty() const { return entries_.empty(); }
  // The image's features under `node`; empty when there are none.
  [[nodiscard]] std::span<const std::uint32_t> features_at(NodeId node) const;

  friend bool operator==(const FeatureVector&, const FeatureVector&) = default;

 private:
  std::vector<FeatureVectorEntry> entries_;
};

}  // namespace stillslam
