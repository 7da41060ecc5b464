#include "stillslam/tracking/map_initializer.hpp"

#include <algorithm>

#include "stillslam/tracking/frame_bow.hpp"
#include "stillslam/tracking/keyframe_inserter.hpp"
#include "stillslam/tracking/tracking_settings.hpp"
#include "stillslam/tracking/two_view_initializer.hpp"

namespace stillslam {

DepthMapInitializer::DepthMapInitializer(Map& map, const Vocabulary& vocabulary, int min_points)
    : map_(map), vocabulary_(vocabulary), min_points_(min_points) {}

std::vector<KeyFrame*> DepthMapInitializer::initialise(Frame& frame) {
  const auto& depth = frame.observations().depth;
  const auto depth_keypoints =
      std::count_if(depth.begin(), depth.end(), [](float d) { return d > 0; });
  if (depth_keypoints < min_points_) {
    return {};
  }
  frame.set_pose(SE3());
  compute_bow(vocabulary_, frame);
  const auto lock = map_.write_lock();
  KeyframeInsertion insertion = insert_initial_keyframe(map_, frame);
  insertion.new_lines = add_lines_from_depth(map_, *insertion.keyframe, frame);
  return {insertion.keyframe};
}

std::unique_ptr<MapInitializer> make_map_initializer(SensorKind sensor, Map& map,
                                                     const Vocabulary& vocabulary,
                                                     const TrackingSettings& settings) {
  if (sensor == SensorKind::monocular) {
    return std::make_unique<TwoViewInitializer>(map, vocabulary, settings.monocular_initializer,
                                                settings.matcher);
  }
  return std::make_unique<DepthMapInitializer>(map, vocabulary, settings.min_initial_points);
}

}  // namespace stillslam
