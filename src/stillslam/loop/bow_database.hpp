#pragma once
// Inverted-file image database (Sivic & Zisserman 2003; DBoW2's database): for every word, the
// images that contain it and their weight, so a query touches only images sharing a word with it.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "stillslam/loop/bow_vector.hpp"

namespace stillslam {

using ImageId = std::uint64_t;

struct BowQueryResult {
  ImageId image = 0;
  double score = 0.0;  // L1 score, as l1_score() of the query and the image's vector

  friend bool operator==(const BowQueryResult&, const BowQueryResult&) = default;
};

class BowDatabase {
 public:
  // Vectors must come from a vocabulary with `word_count` words.
  explicit BowDatabase(std::size_t word_count);

  // Throws std::invalid_argument when `image` is already stored or a word is out of range.
  void add(ImageId image, BowVector bow);
  // Returns false when `image` is not stored.
  bool remove(ImageId image);
  void clear();

  [[nodiscard]] std::size_t size() const { return images_.size(); }
  [[nodiscard]] bool contains(ImageId image) const { return images_.contains(image); }
  [[nodiscard]] const BowVector* find(ImageId image) const;
  [[nodiscard]] std::size_t word_count() const { return inverted_.size(); }
  // How many stored images contain `word`.
  [[nodiscard]] std::size_t images_with_word(WordId word) const {
    return inverted_.at(word).size();
  }

  // The `max_results` stored images with the highest L1 score against `bow`, best first (equal
  // scores: lower image id first). Only images sharing a word with the query can score above 0,
  // and only those are returned. `accept`, when given, filters images before scoring (e.g. to
  // leave out the query keyframe's covisible neighbours).
  [[nodiscard]] std::vector<BowQueryResult> query(
      const BowVector& bow, std::size_t max_results,
      const std::function<bool(ImageId)>& accept = {}) const;

 private:
  struct Posting {
    ImageId image;
    double weight;
  };
  std::vector<std::vector<Posting>> inverted_;  // indexed by word
  std::unordered_map<ImageId, BowVector> images_;
};

}  // namespace stillslam
