#include "stillslam/map/map_line.hpp"

#include <vector>

#include "stillslam/map/keyframe.hpp"

namespace stillslam {

MapLine::MapLine(std::uint64_t id, const LineSegment3d& segment_world, KeyFrame* reference,
                 std::uint64_t created_in_frame)
    : Landmark(id, reference, created_in_frame),
      segment_(segment_world),
      line_(segment_world.line()) {}

void MapLine::set_segment(const LineSegment3d& segment_world) {
  segment_ = segment_world;
  line_ = segment_world.line();
}

void MapLine::set_line(const PluckerLine& line_world) {
  set_segment(segment_.projected_onto(line_world));
}

void MapLine::add_observation(KeyFrame* keyframe, std::size_t segment) {
  insert_observation(keyframe, segment);
}

void MapLine::erase_observation(KeyFrame* keyframe) {
  if (remove_observation(keyframe) && observations_.empty()) {
    set_bad();
  }
}

void MapLine::compute_distinctive_descriptor() {
  std::vector<const std::uint8_t*> descriptors;
  descriptors.reserve(observations_.size());
  for (const auto& [keyframe, index] : observations_) {
    if (!keyframe->is_bad()) {
      descriptors.push_back(keyframe->observations().lines.features.descriptor(index));
    }
  }
  choose_descriptor(descriptors);
}

void MapLine::set_bad() {
  bad_ = true;
  for (const auto& [keyframe, index] : observations_) {
    keyframe->erase_line_landmark(index);
  }
  observations_.clear();
}

}  // namespace stillslam
