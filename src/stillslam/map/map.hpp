#pragma once
// The map owns every keyframe and landmark, of both kinds (points and lines). Objects are never
// freed while the map lives (bad ones leave the active sets but stay allocated), so the raw
// pointers that link keyframes, landmarks and frames stay valid for as long as anyone can hold
// them.
//
// Locking: one reader-writer lock for the whole map. Tracking, local mapping and loop closing
// take `read_lock()` while they read map state and `write_lock()` while they change it; long
// computations (bundle adjustment, pose graphs) copy what they need under a read lock, work
// without the lock, and write results back under a write lock. In deterministic mode all three
// run on one thread and the lock is never contended.
#include <cstdint>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <vector>

#include "stillslam/map/by_id.hpp"
#include "stillslam/map/keyframe.hpp"
#include "stillslam/map/map_line.hpp"
#include "stillslam/map/map_point.hpp"

namespace stillslam {

// Keyframes and landmarks made outside a map (read from a map file), handed to it whole.
struct MapContents {
  std::vector<std::unique_ptr<KeyFrame>> keyframes;  // by id
  std::vector<std::unique_ptr<MapPoint>> points;     // by id
  std::vector<std::unique_ptr<MapLine>> lines;       // by id
  // Where new ids start (ids of objects culled before the map was saved are not reused); at
  // least one past the largest id above.
  std::uint64_t next_keyframe_id = 0;
  std::uint64_t next_point_id = 0;
  std::uint64_t next_line_id = 0;
};

class Map {
 public:
  Map() = default;
  Map(const Map&) = delete;
  Map& operator=(const Map&) = delete;

  [[nodiscard]] std::shared_lock<std::shared_mutex> read_lock() const {
    return std::shared_lock(mutex_);
  }
  [[nodiscard]] std::unique_lock<std::shared_mutex> write_lock() const {
    return std::unique_lock(mutex_);
  }

  KeyFrame* create_keyframe(const Frame& frame);
  MapPoint* create_point(const Eigen::Vector3d& position_world, KeyFrame* reference,
                         std::uint64_t created_in_frame);
  MapLine* create_line(const LineSegment3d& segment_world, KeyFrame* reference,
                       std::uint64_t created_in_frame);
  // Takes over `contents` (this map must be empty: throws std::logic_error otherwise). The
  // objects keep their ids; new ones are numbered after the largest.
  void adopt(MapContents contents);
  // Removes from the active sets; the object stays allocated (see above).
  void erase_keyframe(KeyFrame* keyframe);
  void erase_point(MapPoint* point);
  void erase_line(MapLine* line);
  // The same, by landmark kind (for code written once for both).
  void erase(MapPoint* point) { erase_point(point); }
  void erase(MapLine* line) { erase_line(line); }

  // Active keyframes and points, ordered by id (deterministic iteration).
  [[nodiscard]] std::vector<KeyFrame*> keyframes() const;
  [[nodiscard]] std::vector<MapPoint*> points() const;
  [[nodiscard]] std::size_t keyframe_count() const { return active_keyframes_.size(); }
  [[nodiscard]] std::size_t point_count() const { return active_points_.size(); }
  [[nodiscard]] std::vector<MapLine*> lines() const;
  [[nodiscard]] std::size_t line_count() const { return active_lines_.size(); }
  // Every keyframe ever created or adopted, culled ones included, by id: the trajectory of
  // frames whose reference keyframe was culled is recovered through its parents.
  [[nodiscard]] const std::vector<std::unique_ptr<KeyFrame>>& all_keyframes() const {
    return keyframe_storage_;
  }
  [[nodiscard]] KeyFrame* origin() const {
    return keyframe_storage_.empty() ? nullptr : keyframe_storage_.front().get();
  }
  [[nodiscard]] std::uint64_t next_keyframe_id() const { return next_keyframe_id_; }
  [[nodiscard]] std::uint64_t next_point_id() const { return next_point_id_; }
  [[nodiscard]] std::uint64_t next_line_id() const { return next_line_id_; }

  // Bumped by loop closing and global BA so trackers know poses moved under them.
  void notify_big_change() { ++big_changes_; }
  [[nodiscard]] std::uint64_t big_changes() const { return big_changes_; }

 private:
  mutable std::shared_mutex mutex_;
  std::vector<std::unique_ptr<KeyFrame>> keyframe_storage_;
  std::vector<std::unique_ptr<MapPoint>> point_storage_;
  std::set<KeyFrame*, ById<KeyFrame>> active_keyframes_;
  std::set<MapPoint*, ById<MapPoint>> active_points_;
  std::vector<std::unique_ptr<MapLine>> line_storage_;
  std::set<MapLine*, ById<MapLine>> active_lines_;
  std::uint64_t big_changes_ = 0;
  std::uint64_t next_keyframe_id_ = 0;
  std::uint64_t next_point_id_ = 0;
  std::uint64_t next_line_id_ = 0;
};

}  // namespace stillslam
