#include "stillslam/mapping/keyframe_integration.hpp"

#include "stillslam/map/map_line.hpp"
#include "stillslam/map/map_point.hpp"

namespace stillslam {
namespace {

// What a landmark recomputes when a keyframe starts observing it.
void refresh(MapPoint& point) {
  point.update_normal_and_depth();
  point.compute_distinctive_descriptor();
}
void refresh(MapLine& line) {
  line.compute_distinctive_descriptor();
}

// One landmark kind: `landmarks` is the keyframe's list, `erase(i)` forgets entry i.
template <typename Landmark, typename Erase>
void integrate(KeyFrame& keyframe, const std::vector<Landmark*>& landmarks, Erase erase,
               std::vector<Landmark*>& created) {
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    Landmark* landmark = landmarks[i];
    if (landmark == nullptr) {
      continue;
    }
    if (landmark->is_bad()) {
      erase(i);
      continue;
    }
    if (!landmark->is_observed_by(&keyframe)) {
      landmark->add_observation(&keyframe, i);
      refresh(*landmark);
    } else if (landmark->index_in(&keyframe) == i &&
               landmark->first_keyframe_id() == keyframe.id()) {
      created.push_back(landmark);
    } else {
      erase(i);  // matched twice in this keyframe: keep the first match
    }
  }
}

}  // namespace

CreatedLandmarks integrate_keyframe(KeyFrame& keyframe) {
  CreatedLandmarks created;
  integrate(
      keyframe, keyframe.landmarks(), [&keyframe](std::size_t i) { keyframe.erase_landmark(i); },
      created.points);
  integrate(
      keyframe, keyframe.line_landmarks(),
      [&keyframe](std::size_t i) { keyframe.erase_line_landmark(i); }, created.lines);
  keyframe.update_connections();
  return created;
}

}  // namespace stillslam
