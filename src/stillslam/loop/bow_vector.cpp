#include "stillslam/loop/bow_vector.hpp"

#include <algorithm>

namespace stillslam {

BowVector BowVector::normalised(std::vector<BowEntry> entries) {
  std::sort(entries.begin(), entries.end(),
            [](const BowEntry& a, const BowEntry& b) { return a.word < b.word; });
  BowVector result;
  result.entries_.reserve(entries.size());
  for (const auto& entry : entries) {
    if (!result.entries_.empty() && result.entries_.back().word == entry.word) {
      result.entries_.back().weight += entry.weight;
    } else {
      result.entries_.push_back(entry);
    }
  }
  std::erase_if(result.entries_, [](const BowEntry& entry) { return !(entry.weight > 0.0); });
  double total = 0.0;
  for (const auto& entry : result.entries_) {
    total += entry.weight;
  }
  for (auto& entry : result.entries_) {
    entry.weight /= total;
  }
  return result;
}

double BowVector::weight_of(WordId word) const {
  const auto found =
      std::lower_bound(entries_.begin(), entries_.end(), word,
                       [](const BowEntry& entry, WordId value) { return entry.word < value; });
  return found != entries_.end() && found->word == word ? found->weight : 0.0;
}

double l1_score(const BowVector& a, const BowVector& b) {
  double score = 0.0;
  auto first = a.entries().begin();
  auto second = b.entries().begin();
  while (first != a.entries().end() && second != b.entries().end()) {
    if (first->word < second->word) {
      ++first;
    } else if (second->word < first->word) {
      ++second;
    } else {
      score += l1_score_term(first->weight, second->weight);
      ++first;
      ++second;
    }
  }
  return score;
}

FeatureVector FeatureVector::from_assignments(
    std::vector<std::pair<NodeId, std::uint32_t>> assignments) {
  std::sort(assignments.begin(), assignments.end());
  FeatureVector result;
  for (const auto& [node, feature] : assignments) {
    if (result.entries_.empty() || result.entries_.back().node != node) {
      result.entries_.push_back({node, {}});
    }
    result.entries_.back().features.push_back(feature);
  }
  return result;
}

std::span<const std::uint32_t> FeatureVector::features_at(NodeId node) const {
  const auto found = std::lower_bound(
      entries_.begin(), entries_.end(), node,
      [](const FeatureVectorEntry& entry, NodeId value) { return entry.node < value; });
  if (found == entries_.end() || found->node != node) {
    return {};
  }
  return found->features;
}

}  // namespace stillslam
