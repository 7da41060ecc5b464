#pragma once
// How tracking starts the map, per sensor: a frame with depth (RGB-D, stereo) starts it alone
// (ORB-SLAM2's StereoInitialization); a monocular camera needs two views with enough parallax
// (tracking/two_view_initializer.hpp). The tracker composes one and asks it each frame until it
// succeeds.
#include <memory>
#include <vector>

#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/map/map.hpp"
#include "stillslam/tracking/tracking_settings.hpp"

namespace stillslam {

class MapInitializer {
 public:
  MapInitializer() = default;
  MapInitializer(const MapInitializer&) = delete;
  MapInitializer& operator=(const MapInitializer&) = delete;
  virtual ~MapInitializer() = default;

  // Tries to start the map with `frame`. On success the frame has its pose, its landmarks and
  // its reference keyframe, and the keyframes made are returned in the order mapping must see
  // them (the frame's own keyframe last); empty while the map cannot start yet. Takes the
  // map's write lock itself.
  virtual std::vector<KeyFrame*> initialise(Frame& frame) = 0;
};

// Whether a frame with `depth_points` depth keypoints and `depth_lines` segments with a 3-D fit
// may start the map: depth_points + points_per_line * depth_lines >= min_points, the lines
// counting only when `lines_enabled`.
[[nodiscard]] bool enough_depth_structure(int depth_points, int depth_lines,
                                          const DepthInitializerSettings& settings,
                                          bool lines_enabled);

// RGB-D and stereo: the first frame with enough depth keypoints (and, with lines, segments with
// a 3-D fit: enough_depth_structure) becomes the first keyframe, each depth keypoint a landmark
// and each segment with a 3-D fit a line landmark.
class DepthMapInitializer final : public MapInitializer {
 public:
  DepthMapInitializer(Map& map, const Vocabulary& vocabulary, DepthInitializerSettings settings,
                      bool lines_enabled);
  std::vector<KeyFrame*> initialise(Frame& frame) override;

 private:
  Map& map_;
  const Vocabulary& vocabulary_;
  DepthInitializerSettings settings_;
  bool lines_enabled_;
};

// The initializer for `sensor` (the two-view one for a monocular rig).
std::unique_ptr<MapInitializer> make_map_initializer(SensorKind sensor, Map& map,
                                                     const Vocabulary& vocabulary,
                                                     const TrackingSettings& settings);

}  // namespace stillslam
