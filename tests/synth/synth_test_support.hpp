#pragma once
// Helpers shared by the synth tests: cached sequences (building a room's textures takes a
// fraction of a second, so each configuration is built once per test binary) and the
// back-projection every geometric check uses.
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stillslam/synth/synthetic_sequence.hpp"

namespace stillslam::synth::fixtures {

inline SynthSettings small_settings(SynthScenario scenario, int frames = 900,
                                    std::uint64_t seed = 1, int width = 320, int height = 240) {
  SynthSettings settings;
  settings.scenario = scenario;
  settings.frames = frames;
  settings.seed = seed;
  return settings.with_image_size(width, height);
}

// For checks of depth, masks and poses only. The geometry does not depend on the textures, and
// coarse ones build in a small fraction of the time that the default 3-mm texels take (under
// ASan the texture build was most of such a test's time).
inline SynthSettings geometry_settings(SynthScenario scenario) {
  SynthSettings settings = small_settings(scenario);
  settings.texel_size = 0.05;
  return settings;
}

// One sequence per (scenario, frames, seed, width, height, depth noise, texel size), built on
// first use.
inline const SyntheticSequence& cached_sequence(const SynthSettings& settings) {
  using Key = std::tuple<int, int, std::uint64_t, int, int, bool, double>;
  static std::mutex mutex;
  static std::map<Key, std::unique_ptr<SyntheticSequence>> cache;
  const Key key{static_cast<int>(settings.scenario),
                settings.frames,
                settings.seed,
                settings.width,
                settings.height,
                settings.depth_noise.enabled,
                settings.texel_size};
  const std::lock_guard lock(mutex);
  auto& entry = cache[key];
  if (!entry) {
    entry = std::make_unique<SyntheticSequence>(settings);
  }
  return *entry;
}

// World point seen at pixel (u, v) with stored depth `raw` (uint16) in `frame`.
inline Eigen::Vector3d back_project(const SyntheticSequence& sequence, std::size_t frame, int u,
                                    int v, std::uint16_t raw) {
  const SynthSettings& s = sequence.settings();
  const double z = raw / s.depth_factor;
  const Eigen::Vector3d camera_point((u - s.cx) * z / s.fx, (v - s.cy) * z / s.fy, z);
  return sequence.pose(frame) * camera_point;
}

// Largest error of a back-projected point caused by depth quantisation (half a step along z,
// stretched by the ray's slant), plus floating-point slack.
inline double quantisation_tolerance(const SynthSettings& s, int u, int v) {
  const double slant = Eigen::Vector3d((u - s.cx) / s.fx, (v - s.cy) / s.fy, 1.0).norm();
  return 0.5 / s.depth_factor * slant + 1e-7;
}

}  // namespace stillslam::synth::fixtures
