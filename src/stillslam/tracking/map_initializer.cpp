#include "stillslam/tracking/map_initializer.hpp"

#include <algorithm>

#include "stillslam/tracking/frame_bow.hpp"
#include "stillslam/tracking/keyframe_inserter.hpp"
#include "stillslam/tracking/tracking_settings.hpp"
#include "stillslam/tracking/two_view_initializer.hpp"

namespace stillslam {

bool enough_depth_structure(int depth_points, int depth_lines,
                            const DepthInitializerSettings& settings, bool lines_enabled) {
  if (depth_points >= settings.min_points) {
    return true;  // the points alone, as without lines (no floating point on that path)
  }
  return lines_enabled && static_cast<double>(depth_points) +
                                  settings.points_per_line * static_cast<double>(depth_lines) >=
                              static_cast<double>(settings.min_points);
}

DepthMapInitializer::DepthMapInitializer(Map& map, const Vocabulary& vocabulary,
                                         DepthInitializerSettings settings, bool lines_enabled)
    : map_(map), vocabulary_(vocabulary), settings_(settings), lines_enabled_(lines_enabled) {}

std::vector<KeyFrame*> DepthMapInitializer::initialise(Frame& frame) {
  const auto& depth = frame.observations().depth;
  const auto depth_points =
      std::count_if(depth.begin(), depth.end(), [](float d) { return d > 0; });
  const auto& lines_from_depth = frame.observations().lines.from_depth;
  const auto depth_lines =
      std::count_if(lines_from_depth.begin(), lines_from_depth.end(),
                    [](const std::optional<LineSegment3d>& line) { return line.has_value(); });
  if (!enough_depth_structure(static_cast<int>(depth_points), static_cast<int>(depth_lines),
                              settings_, lines_enabled_)) {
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
  return std::make_unique<DepthMapInitializer>(map, vocabulary, settings.depth_initializer,
                                               settings.lines.enabled);
}

}  // namespace stillslam
