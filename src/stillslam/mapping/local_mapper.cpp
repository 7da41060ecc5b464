#include "stillslam/mapping/local_mapper.hpp"

#include "stillslam/mapping/keyframe_culling.hpp"
#include "stillslam/mapping/keyframe_integration.hpp"
#include "stillslam/mapping/landmark_triangulation.hpp"
#include "stillslam/mapping/local_bundle_adjustment.hpp"
#include "stillslam/mapping/neighbour_fusion.hpp"

namespace stillslam {
namespace {

// ORB-SLAM2's mapping matchers: ratio 0.6; triangulation pairs skip the rotation check (two
// keyframes far apart may legitimately disagree with one dominant rotation).
OrbMatcherSettings with_ratio(float ratio, bool check_orientation) {
  OrbMatcherSettings settings;
  settings.nn_ratio = ratio;
  settings.check_orientation = check_orientation;
  return settings;
}

}  // namespace

LocalMapper::LocalMapper(Map& map, KeyframeDatabase& database, MappingSettings settings)
    : map_(map),
      database_(database),
      settings_(std::move(settings)),
      triangulation_matcher_(with_ratio(0.6F, false)),
      fusion_matcher_(with_ratio(0.6F, true)) {}

MappingReport LocalMapper::process(KeyFrame& keyframe, const std::function<bool()>& more_waiting,
                                   const std::atomic<bool>* stop_flag) {
  MappingReport report;
  {
    const auto lock = map_.write_lock();
    const CreatedLandmarks created = integrate_keyframe(keyframe);
    for (MapPoint* point : created.points) {
      recent_.add(point);
    }
    for (MapLine* line : created.lines) {
      recent_lines_.add(line);
    }
    report.culled_landmarks = recent_.cull(map_, keyframe.id(), settings_) +
                              recent_lines_.cull(map_, keyframe.id(), settings_) +
                              cull_moved_landmarks(map_, keyframe, settings_);
    for (MapPoint* point :
         triangulate_new_landmarks(map_, keyframe, triangulation_matcher_, settings_)) {
      recent_.add(point);
    }
    if (!more_waiting()) {
      report.fused = fuse_with_neighbours(keyframe, fusion_matcher_, settings_);
    }
  }
  if (!more_waiting() && map_.keyframe_count() > 2) {
    const auto ba = adjust_local_window(map_, keyframe, settings_, stop_flag);
    report.bundle_adjusted = true;
    report.bundle_adjustment_aborted = ba.aborted;
  }
  {
    const auto lock = map_.write_lock();
    if (!more_waiting()) {
      report.culled_keyframes =
          cull_redundant_keyframes(map_, database_, keyframe, settings_).size();
    }
    if (!keyframe.is_bad()) {
      database_.add(&keyframe);
    }
  }
  return report;
}

}  // namespace stillslam
