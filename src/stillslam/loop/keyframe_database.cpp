#include "stillslam/loop/keyframe_database.hpp"

#include <algorithm>
#include <set>

namespace stillslam {
namespace {
constexpr std::size_t kMaxQueryResults = 50;
constexpr std::size_t kGroupSize = 10;
constexpr double kGroupScoreFraction = 0.75;
}  // namespace

void KeyframeDatabase::add(KeyFrame* keyframe) {
  database_.add(keyframe->id(), keyframe->observations().bow);
  keyframes_[keyframe->id()] = keyframe;
}

void KeyframeDatabase::erase(const KeyFrame* keyframe) {
  database_.remove(keyframe->id());
  keyframes_.erase(keyframe->id());
}

void KeyframeDatabase::clear() {
  database_.clear();
  keyframes_.clear();
}

std::vector<KeyFrame*> KeyframeDatabase::grouped_candidates(
    const BowVector& bow, double min_score, const std::function<bool(ImageId)>& accept) const {
  const auto results = database_.query(bow, kMaxQueryResults, accept);
  std::map<ImageId, double> score_of;
  for (const auto& result : results) {
    if (result.score >= min_score) {
      score_of[result.image] = result.score;
    }
  }
  // Each candidate's group: itself and its best covisibles that also scored; the group votes
  // for its best-scoring member.
  struct Group {
    double score = 0.0;
    KeyFrame* best = nullptr;
  };
  std::vector<Group> groups;
  double best_group_score = 0.0;
  for (const auto& [id, score] : score_of) {
    KeyFrame* keyframe = keyframes_.at(id);
    if (keyframe->is_bad()) {
      continue;
    }
    Group group{score, keyframe};
    double best_member = score;
    for (KeyFrame* neighbour : keyframe->best_covisibles(kGroupSize)) {
      const auto it = score_of.find(neighbour->id());
      if (it == score_of.end()) {
        continue;
      }
      group.score += it->second;
      if (it->second > best_member) {
        best_member = it->second;
        group.best = neighbour;
      }
    }
    best_group_score = std::max(best_group_score, group.score);
    groups.push_back(group);
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const Group& a, const Group& b) { return a.score > b.score; });
  std::vector<KeyFrame*> candidates;
  std::set<KeyFrame*, ById<KeyFrame>> seen;
  for (const auto& group : groups) {
    if (group.score < kGroupScoreFraction * best_group_score) {
      break;
    }
    if (!group.best->is_bad() && seen.insert(group.best).second) {
      candidates.push_back(group.best);
    }
  }
  return candidates;
}

std::vector<KeyFrame*> KeyframeDatabase::relocalisation_candidates(const BowVector& bow) const {
  return grouped_candidates(bow, 0.0, {});
}

std::vector<KeyFrame*> KeyframeDatabase::loop_candidates(const KeyFrame& keyframe,
                                                         double min_score) const {
  std::set<std::uint64_t> connected;
  connected.insert(keyframe.id());
  for (const auto& [other, weight] : keyframe.connections()) {
    connected.insert(other->id());
  }
  return grouped_candidates(keyframe.observations().bow, min_score,
                            [&connected](ImageId id) { return !connected.contains(id); });
}

}  // namespace stillslam
