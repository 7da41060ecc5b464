#include "stillslam/map/map.hpp"

namespace stillslam {

KeyFrame* Map::create_keyframe(const Frame& frame) {
  keyframe_storage_.push_back(std::make_unique<KeyFrame>(keyframe_storage_.size(), frame));
  KeyFrame* keyframe = keyframe_storage_.back().get();
  active_keyframes_.insert(keyframe);
  return keyframe;
}

MapPoint* Map::create_point(const Eigen::Vector3d& position_world, KeyFrame* reference,
                            std::uint64_t created_in_frame) {
  point_storage_.push_back(std::make_unique<MapPoint>(point_storage_.size(), position_world,
                                                      reference, created_in_frame));
  MapPoint* point = point_storage_.back().get();
  active_points_.insert(point);
  return point;
}

void Map::erase_keyframe(KeyFrame* keyframe) {
  active_keyframes_.erase(keyframe);
}

void Map::erase_point(MapPoint* point) {
  active_points_.erase(point);
}

namespace {
template <typename T, typename Set>
std::vector<T*> good_members(const Set& active) {
  std::vector<T*> result;
  result.reserve(active.size());
  for (T* member : active) {
    if (!member->is_bad()) {
      result.push_back(member);
    }
  }
  return result;
}
}  // namespace

std::vector<KeyFrame*> Map::keyframes() const {
  return good_members<KeyFrame>(active_keyframes_);
}

std::vector<MapPoint*> Map::points() const {
  return good_members<MapPoint>(active_points_);
}

MapLine* Map::create_line(const LineSegment3d& segment_world, KeyFrame* reference,
                          std::uint64_t created_in_frame) {
  line_storage_.push_back(
      std::make_unique<MapLine>(line_storage_.size(), segment_world, reference, created_in_frame));
  MapLine* line = line_storage_.back().get();
  active_lines_.insert(line);
  return line;
}

void Map::erase_line(MapLine* line) {
  active_lines_.erase(line);
}

std::vector<MapLine*> Map::lines() const {
  return good_members<MapLine>(active_lines_);
}

}  // namespace stillslam
