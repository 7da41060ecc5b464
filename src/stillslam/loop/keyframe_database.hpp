#pragma once
// Keyframes indexed by their bag-of-words vectors, for the two place-recognition queries of
// ORB-SLAM: relocalisation candidates for a lost frame, and loop candidates for a new keyframe.
// Candidates are scored in groups (a keyframe with its best covisibles), so a place seen by
// several keyframes outweighs one lucky match. Guarded by the map's lock like the keyframes.
#include <vector>

#include "stillslam/loop/bow_database.hpp"
#include "stillslam/map/by_id.hpp"
#include "stillslam/map/keyframe.hpp"

namespace stillslam {

class KeyframeDatabase {
 public:
  explicit KeyframeDatabase(std::size_t word_count) : database_(word_count) {}

  void add(KeyFrame* keyframe);
  void erase(const KeyFrame* keyframe);
  void clear();
  [[nodiscard]] std::size_t size() const { return database_.size(); }

  // Keyframes that look like `bow`, best groups first (ORB-SLAM's
  // DetectRelocalizationCandidates): top results by L1 score, accumulated over each candidate's
  // 10 best covisibles, keeping groups above 75 % of the best group's score.
  [[nodiscard]] std::vector<KeyFrame*> relocalisation_candidates(const BowVector& bow) const;

  // Loop candidates for `keyframe`: not connected to it in the covisibility graph, scoring at
  // least `min_score` (the lowest score among its own covisibles), grouped as above.
  [[nodiscard]] std::vector<KeyFrame*> loop_candidates(const KeyFrame& keyframe,
                                                       double min_score) const;

 private:
  [[nodiscard]] std::vector<KeyFrame*> grouped_candidates(
      const BowVector& bow, double min_score, const std::function<bool(ImageId)>& accept) const;

  BowDatabase database_;
  std::map<ImageId, KeyFrame*> keyframes_;
};

}  // namespace stillslam
