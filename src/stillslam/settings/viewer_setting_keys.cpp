// The keys of the browser viewer (viewer/): what `run --viewer` publishes and serves.
#include <string>

#include "stillslam/settings/setting_key_builders.hpp"

namespace stillslam {

std::vector<SettingKey> viewer_setting_keys() {
  using namespace setting_keys;  // NOLINT(google-build-using-namespace): the table's vocabulary
  std::vector<SettingKey> keys;
  keys.push_back(int_key(
      "Viewer.mapEveryFrames",
      "run --viewer: a map snapshot at each new keyframe and at least every N frames, >= 1",
      kAtLeastOne, [](auto& s) -> auto& { return s.viewer.map_every_frames; }));
  keys.push_back(int_key(
      "Viewer.framesPerSecond",
      "run --viewer: frame snapshots (frame events and images) per second at most, >= 1",
      kAtLeastOne, [](auto& s) -> auto& { return s.viewer.frames_per_second; }));
  keys.push_back(int_key(
      "Viewer.mapsPerSecond", "run --viewer: map snapshots per second at most, >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.viewer.maps_per_second; }));
  keys.push_back(int_key(
      "Viewer.maxClients", "run --viewer / view: event streams served at once, >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.viewer.max_clients; }));
  keys.push_back(int_key(
      "Viewer.jpegQuality", "the frame view's JPEG quality, 1..100", kPercent,
      [](auto& s) -> auto& { return s.viewer.jpeg_quality; }));
  keys.push_back(int_key(
      "Viewer.imageWidth", "frames wider than this (px) are scaled down for the page, >= 1",
      kAtLeastOne, [](auto& s) -> auto& { return s.viewer.image_width; }));
  return keys;
}

}  // namespace stillslam
