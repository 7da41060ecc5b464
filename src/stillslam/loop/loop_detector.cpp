#include "stillslam/loop/loop_detector.hpp"

#include <algorithm>

namespace stillslam {

std::vector<KeyFrame*> LoopDetector::detect(const KeyFrame& keyframe,
                                            const KeyframeDatabase& database) {
  // The lowest similarity to an own neighbour is the bar a loop candidate must clear.
  double min_score = 1.0;
  for (const KeyFrame* neighbour : keyframe.covisibles()) {
    if (!neighbour->is_bad()) {
      min_score =
          std::min(min_score, l1_score(keyframe.observations().bow, neighbour->observations().bow));
    }
  }
  const auto candidates = database.loop_candidates(keyframe, min_score);
  if (candidates.empty()) {
    groups_.clear();
    return {};
  }
  std::vector<KeyFrame*> consistent;
  std::vector<ConsistentGroup> current;
  std::vector<bool> extended(groups_.size(), false);
  for (KeyFrame* candidate : candidates) {
    ConsistentGroup group;
    group.keyframes.insert(candidate);
    for (KeyFrame* neighbour : candidate->covisibles()) {
      group.keyframes.insert(neighbour);
    }
    bool enough = false;
    bool consistent_with_any = false;
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      const bool shares =
          std::any_of(group.keyframes.begin(), group.keyframes.end(),
                      [&](KeyFrame* k) { return groups_[g].keyframes.contains(k); });
      if (!shares) {
        continue;
      }
      consistent_with_any = true;
      const int consistency = groups_[g].consistency + 1;
      if (!extended[g]) {
        current.push_back({group.keyframes, consistency});
        extended[g] = true;
      }
      if (consistency >= settings_.min_consistent_groups && !enough) {
        consistent.push_back(candidate);
        enough = true;
      }
    }
    if (!consistent_with_any) {
      current.push_back({group.keyframes, 0});
    }
  }
  groups_ = std::move(current);
  return consistent;
}

}  // namespace stillslam
