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

std::vector<KeyFrame*> Map::keyframes() const {
  std::vector<KeyFrame*> result;
  result.reserve(active_keyframes_.size());
  for (KeyFrame* keyframe : active_keyframes_) {
    if (!keyframe->is_bad()) {
      result.push_back(keyframe);
    }
  }
  return result;
}

std::vector<MapPoint*> Map::points() const {
  std::vector<MapPoint*> result;
  result.reserve(active_points_.size());
  for (MapPoint* point : active_points_) {
    if (!point->is_bad()) {
      result.push_back(point);
    }
  }
  return result;
}

}  // namespace stillslam
