#include "stillslam/loop/map_merger.hpp"

#include <stdexcept>

namespace stillslam {
namespace {

// Step 1: every object of the absorbed map into the kept map's frame. Landmarks belong to the
// map of their reference keyframe (maps share none before they merge).
void move_into_kept_frame(Map& map, const Atlas& atlas, const SE3& kept_from_absorbed,
                          MapIndex absorbed, MapMergeReport& report) {
  const SE3 absorbed_from_kept = kept_from_absorbed.inverse();
  for (const auto& keyframe : map.all_keyframes()) {
    if (atlas.map_of(*keyframe) == absorbed) {
      if (keyframe->anchors_map()) {
        report.absorbed_origin_timestamp = keyframe->timestamp();
      }
      keyframe->set_pose(keyframe->pose() * absorbed_from_kept);  // T_cw' = T_cw T_w'w^-1
      keyframe->set_anchors_map(false);  // the kept map's anchor fixes the merged map
      ++report.moved_keyframes;
    }
  }
  const auto in_absorbed = [&](const Landmark& landmark) {
    const KeyFrame* reference = landmark.reference_keyframe();
    return reference != nullptr && atlas.map_of(*reference) == absorbed;
  };
  for (MapPoint* point : map.points()) {
    if (in_absorbed(*point)) {
      point->set_position(kept_from_absorbed * point->position());
      point->update_normal_and_depth();
      ++report.moved_points;
    }
  }
  for (MapLine* line : map.lines()) {
    if (in_absorbed(*line)) {
      line->set_segment(
          {kept_from_absorbed * line->segment().start, kept_from_absorbed * line->segment().end});
      ++report.moved_lines;
    }
  }
}

// The absorbed map's spanning tree is re-rooted at the keyframe (the parent links on its path to
// the old root reversed) and hung from the candidate, so the merged map has one tree from the
// kept map's origin (the trajectory and the global BA's write-back walk it).
void hang_tree_from(KeyFrame& keyframe, KeyFrame& candidate) {
  std::vector<KeyFrame*> path{&keyframe};
  while (path.back()->parent() != nullptr) {
    path.push_back(path.back()->parent());
  }
  for (std::size_t i = path.size() - 1; i > 0; --i) {
    path[i]->restore_parent(path[i - 1]);
  }
  keyframe.restore_parent(&candidate);
}

}  // namespace

MapMergeReport merge_maps(Map& map, Atlas& atlas, KeyFrame& keyframe, const VerifiedLoop& link,
                          const LoopSettings& settings) {
  MapMergeReport report;
  {
    const auto lock = map.write_lock();
    report.kept = atlas.map_of(*link.candidate);
    report.absorbed = atlas.map_of(keyframe);
    if (report.kept == report.absorbed) {
      throw std::logic_error("merge_maps: the link lies within one map (a loop)");
    }
    // The link says T_cw(kept) = corrected_S_cw for the keyframe whose T_cw(absorbed) is
    // pose(): T_w(kept)_w(absorbed) = corrected_S_cw^-1 pose(). Merges are RGB-D/stereo only:
    // the scale is 1.
    report.kept_from_absorbed = link.corrected_S_cw.rigid().inverse() * keyframe.pose();
    move_into_kept_frame(map, atlas, report.kept_from_absorbed, report.absorbed, report);
    hang_tree_from(keyframe, *link.candidate);
    atlas.merge(report.kept, report.absorbed);
    map.notify_big_change();
  }
  // The window correction is now the identity: what is left is fusion and the essential graph.
  report.correction = correct_loop(map, keyframe, link, settings);
  MappingSettings welding;
  welding.local_ba = settings.welding_ba;
  report.welding = adjust_local_window(map, keyframe, welding, nullptr);
  return report;
}

}  // namespace stillslam
