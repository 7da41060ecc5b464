#pragma once
// One synthetic RGB-D sequence: the settings, the scene and camera path they determine, and
// random access to every frame's timestamp, ground-truth pose and rendered images.
#include <cstddef>
#include <cstdint>
#include <functional>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/geometry/se3.hpp"
#include "stillslam/synth/camera_path.hpp"
#include "stillslam/synth/renderer.hpp"
#include "stillslam/synth/scene.hpp"
#include "stillslam/synth/synth_settings.hpp"

namespace stillslam::synth {

class SyntheticSequence {
 public:
  // Validates the settings (throws stillslam::Error) and builds the scene's textures.
  explicit SyntheticSequence(const SynthSettings& settings);

  SyntheticSequence(const SyntheticSequence&) = delete;
  SyntheticSequence& operator=(const SyntheticSequence&) = delete;

  [[nodiscard]] const SynthSettings& settings() const { return settings_; }
  [[nodiscard]] const Scene& scene() const { return scene_; }
  [[nodiscard]] const CameraPath& path() const { return path_; }
  [[nodiscard]] PinholeCamera camera() const { return settings_.camera(); }
  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(settings_.frames); }

  // Seconds since frame 0 (k / fps): the time the scene's movers are posed at.
  [[nodiscard]] double time_of(std::size_t frame) const;
  // start_timestamp + time_of(frame), as written to the TUM lists.
  [[nodiscard]] double timestamp(std::size_t frame) const;
  // Ground truth T_world_camera (camera-to-world).
  [[nodiscard]] SE3 pose(std::size_t frame) const;
  // Throws std::out_of_range for frame >= size(). With settings().exposure the colour is
  // motion-blurred across the exposure and the mask marks every pixel a mover covered during
  // it; depth is the mid-exposure instant's.
  [[nodiscard]] SynthFrame render(std::size_t frame) const;
  // The view of the right camera of a rectified pair: stereo_baseline along the camera's x.
  [[nodiscard]] SynthFrame render_right(std::size_t frame) const;
  // T_left_right of that pair.
  [[nodiscard]] SE3 left_from_right() const;

 private:
  // The view at `time` of the camera whose T_world_camera at any instant `camera_at` gives.
  [[nodiscard]] SynthFrame render_view(double time, const std::function<SE3(double)>& camera_at,
                                       std::uint64_t noise_key) const;

  SynthSettings settings_;
  Scene scene_;
  CameraPath path_;
  FrameRenderer renderer_;
};

}  // namespace stillslam::synth
