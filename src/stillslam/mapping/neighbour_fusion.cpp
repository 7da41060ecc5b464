#include "stillslam/mapping/neighbour_fusion.hpp"

namespace stillslam {

int fuse_with_neighbours(KeyFrame& keyframe, const LandmarkMatcher& matcher,
                         const MappingSettings& settings) {
  std::vector<KeyFrame*> targets;
  const auto mark = [&keyframe, &targets](KeyFrame* candidate) {
    if (candidate == nullptr || candidate->is_bad() || candidate == &keyframe ||
        candidate->fuse_target_for_keyframe == keyframe.id()) {
      return;
    }
    candidate->fuse_target_for_keyframe = keyframe.id();
    targets.push_back(candidate);
  };
  for (KeyFrame* neighbour :
       keyframe.best_covisibles(static_cast<std::size_t>(settings.fusion_neighbours))) {
    mark(neighbour);
  }
  const std::size_t first_order = targets.size();
  for (std::size_t k = 0; k < first_order; ++k) {
    for (KeyFrame* second :
         targets[k]->best_covisibles(static_cast<std::size_t>(settings.fusion_second_neighbours))) {
      mark(second);
    }
  }

  int fused = 0;
  std::vector<MapPoint*> own;
  for (MapPoint* point : keyframe.landmarks()) {
    if (point != nullptr && !point->is_bad()) {
      own.push_back(point);
    }
  }
  for (KeyFrame* target : targets) {
    fused += matcher.fuse(*target, own, settings.fusion_radius);
  }
  std::vector<MapPoint*> candidates;
  for (KeyFrame* target : targets) {
    for (MapPoint* point : target->landmarks()) {
      if (point == nullptr || point->is_bad() ||
          point->fuse_candidate_for_keyframe == keyframe.id()) {
        continue;
      }
      point->fuse_candidate_for_keyframe = keyframe.id();
      candidates.push_back(point);
    }
  }
  fused += matcher.fuse(keyframe, candidates, settings.fusion_radius);

  for (MapPoint* point : keyframe.landmarks()) {
    if (point != nullptr && !point->is_bad()) {
      point->compute_distinctive_descriptor();
      point->update_normal_and_depth();
    }
  }
  keyframe.update_connections();
  return fused;
}

}  // namespace stillslam
