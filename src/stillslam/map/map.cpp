#include "stillslam/map/map.hpp"

#include <algorithm>
#include <stdexcept>

namespace stillslam {
namespace {
// Moves `objects` (ordered by id) into the storage and active set; returns the next free id.
template <typename T, typename Active>
std::uint64_t adopt_all(std::vector<std::unique_ptr<T>> objects, std::uint64_t next_id,
                        std::vector<std::unique_ptr<T>>& storage, Active& active) {
  for (auto& object : objects) {
    next_id = std::max(next_id, object->id() + 1);
    active.insert(object.get());
    storage.push_back(std::move(object));
  }
  return next_id;
}
}  // namespace

void Map::adopt(MapContents contents) {
  if (!keyframe_storage_.empty() || !point_storage_.empty() || !line_storage_.empty()) {
    throw std::logic_error("Map::adopt: the map is not empty");
  }
  next_keyframe_id_ = adopt_all(std::move(contents.keyframes), contents.next_keyframe_id,
                                keyframe_storage_, active_keyframes_);
  next_point_id_ =
      adopt_all(std::move(contents.points), contents.next_point_id, point_storage_, active_points_);
  next_line_id_ =
      adopt_all(std::move(contents.lines), contents.next_line_id, line_storage_, active_lines_);
}

KeyFrame* Map::create_keyframe(const Frame& frame) {
  keyframe_storage_.push_back(std::make_unique<KeyFrame>(next_keyframe_id_++, frame));
  KeyFrame* keyframe = keyframe_storage_.back().get();
  active_keyframes_.insert(keyframe);
  return keyframe;
}

MapPoint* Map::create_point(const Eigen::Vector3d& position_world, KeyFrame* reference,
                            std::uint64_t created_in_frame) {
  point_storage_.push_back(
      std::make_unique<MapPoint>(next_point_id_++, position_world, reference, created_in_frame));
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
      std::make_unique<MapLine>(next_line_id_++, segment_world, reference, created_in_frame));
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
