#include "stillslam/loop/bow_database.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace stillslam {

BowDatabase::BowDatabase(std::size_t word_count) : inverted_(word_count) {}

void BowDatabase::add(ImageId image, BowVector bow) {
  if (images_.contains(image)) {
    throw std::invalid_argument("BowDatabase::add: image " + std::to_string(image) +
                                " is already stored");
  }
  for (const auto& entry : bow.entries()) {
    if (entry.word >= inverted_.size()) {
      throw std::invalid_argument("BowDatabase::add: word " + std::to_string(entry.word) +
                                  " is outside the vocabulary's " +
                                  std::to_string(inverted_.size()) + " words");
    }
  }
  for (const auto& entry : bow.entries()) {
    inverted_[entry.word].push_back({image, entry.weight});
  }
  images_.emplace(image, std::move(bow));
}

bool BowDatabase::remove(ImageId image) {
  const auto found = images_.find(image);
  if (found == images_.end()) {
    return false;
  }
  for (const auto& entry : found->second.entries()) {
    std::erase_if(inverted_[entry.word],
                  [image](const Posting& posting) { return posting.image == image; });
  }
  images_.erase(found);
  return true;
}

void BowDatabase::clear() {
  for (auto& postings : inverted_) {
    postings.clear();
  }
  images_.clear();
}

const BowVector* BowDatabase::find(ImageId image) const {
  const auto found = images_.find(image);
  return found == images_.end() ? nullptr : &found->second;
}

std::vector<BowQueryResult> BowDatabase::query(const BowVector& bow, std::size_t max_results,
                                               const std::function<bool(ImageId)>& accept) const {
  // Accumulates the L1 score's per-word terms image by image, in the query's (ascending) word
  // order, the order l1_score() adds them in too.
  std::unordered_map<ImageId, double> scores;
  for (const auto& entry : bow.entries()) {
    if (entry.word >= inverted_.size()) {
      continue;  // a word this database cannot hold is in none of its images
    }
    for (const auto& posting : inverted_[entry.word]) {
      if (accept && !accept(posting.image)) {
        continue;
      }
      scores[posting.image] += l1_score_term(entry.weight, posting.weight);
    }
  }
  std::vector<BowQueryResult> results;
  results.reserve(scores.size());
  for (const auto& [image, score] : scores) {
    results.push_back({image, score});
  }
  const auto better = [](const BowQueryResult& a, const BowQueryResult& b) {
    return a.score != b.score ? a.score > b.score : a.image < b.image;
  };
  const std::size_t kept = std::min(max_results, results.size());
  std::partial_sort(results.begin(), results.begin() + static_cast<std::ptrdiff_t>(kept),
                    results.end(), better);
  results.resize(kept);
  return results;
}

}  // namespace stillslam
