#pragma once
// How tracking starts the map, per sensor: a frame with depth (RGB-D, stereo) starts it alone
// (ORB-SLAM2's StereoInitialization); a monocular camera needs two views with enough parallax
// (tracking/two_view_initializer.hpp). The tracker composes one and asks it each frame until it
// succeeds.
#include <memory>
#include <vector>

#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/map/map.hpp"

namespace stillslam {

struct TrackingSettings;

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

// RGB-D and stereo: the first frame with enough depth keypoints becomes the first keyframe, each
// depth keypoint a landmark (and each segment with a 3-D fit a line landmark).
class DepthMapInitializer final : public MapInitializer {
 public:
  DepthMapInitializer(Map& map, const Vocabulary& vocabulary, int min_points);
  std::vector<KeyFrame*> initialise(Frame& frame) override;

 private:
  Map& map_;
  const Vocabulary& vocabulary_;
  int min_points_;
};

// The initializer for `sensor` (the two-view one for a monocular rig).
std::unique_ptr<MapInitializer> make_map_initializer(SensorKind sensor, Map& map,
                                                     const Vocabulary& vocabulary,
                                                     const TrackingSettings& settings);

}  // namespace stillslam
