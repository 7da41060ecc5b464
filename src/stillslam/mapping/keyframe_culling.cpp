#include "stillslam/mapping/keyframe_culling.hpp"

namespace stillslam {
namespace {

bool is_redundant(const KeyFrame& candidate, const MappingSettings& settings) {
  const auto& features = candidate.features();
  const auto& observations = candidate.observations();
  int considered = 0;
  int redundant = 0;
  for (std::size_t i = 0; i < candidate.size(); ++i) {
    const MapPoint* point = candidate.landmark(i);
    if (point == nullptr || point->is_bad()) {
      continue;
    }
    // With depth, only close points count: far ones are seen poorly by every keyframe.
    if (candidate.rig().has_depth() &&
        (observations.depth[i] > candidate.rig().close_depth || observations.depth[i] <= 0.0F)) {
      continue;
    }
    ++considered;
    if (point->observation_count() <= settings.redundant_observers) {
      continue;
    }
    const int octave = features.keypoints[i].octave;
    int observers = 0;
    for (const auto& [other, index] : point->observations()) {
      if (other == &candidate) {
        continue;
      }
      if (other->features().keypoints[index].octave <= octave + 1 &&
          ++observers >= settings.redundant_observers) {
        break;
      }
    }
    if (observers >= settings.redundant_observers) {
      ++redundant;
    }
  }
  return considered > 0 && redundant > settings.redundant_fraction * considered;
}

}  // namespace

std::vector<KeyFrame*> cull_redundant_keyframes(Map& map, KeyframeDatabase& database,
                                                KeyFrame& keyframe,
                                                const MappingSettings& settings) {
  std::vector<KeyFrame*> culled;
  for (KeyFrame* candidate : keyframe.covisibles()) {
    if (candidate->anchors_map() || candidate->is_bad() || candidate->not_erase ||
        !candidate->loop_edges().empty()) {
      continue;
    }
    if (is_redundant(*candidate, settings)) {
      candidate->set_bad();
      map.erase_keyframe(candidate);
      database.erase(candidate);
      culled.push_back(candidate);
    }
  }
  return culled;
}

}  // namespace stillslam
