// The keys of image enhancement before tracking (enhance/): whether frames are deblurred, which
// ones, and how.
#include <string>

#include "stillslam/settings/setting_key_builders.hpp"

namespace stillslam {

std::vector<SettingKey> enhance_setting_keys() {
  using namespace setting_keys;  // NOLINT(google-build-using-namespace): the table's vocabulary
  std::vector<SettingKey> keys;
  keys.push_back(flag_key(
      "Enhance.enabled",
      "1 = deblur frames that are blurred while the camera moves, by the predicted motion; "
      "0 = off (default). The blur measure is in stats.json either way",
      [](auto& s) -> auto& { return s.enhance.enabled; }));
  keys.push_back(real_key(
      "Enhance.blurThreshold", {},
      "frames whose blur measure (0 sharp .. 1 flat) reaches this are "
      "deblurred, in [0, 1]",
      kUnitInterval, [](auto& s) -> auto& { return s.enhance.blur_threshold; }));
  keys.push_back(real_key(
      "Enhance.exposureMs", {}, "the colour camera's exposure time (ms), > 0", kPositive,
      [](auto& s) -> auto& { return s.enhance.exposure_ms; }));
  keys.push_back(real_key(
      "Enhance.minKernelPx", {},
      "a predicted motion blur shorter than this (px) is left alone, >= 0", kNonNegativeReal,
      [](auto& s) -> auto& { return s.enhance.min_kernel_px; }));
  keys.push_back(real_key(
      "Enhance.maxKernelPx", {}, "predicted motion blur is clipped to this length (px), > 0",
      kPositive, [](auto& s) -> auto& { return s.enhance.max_kernel_px; }));
  keys.push_back(real_key(
      "Enhance.noiseToSignal", {},
      "the Wiener filter's noise-to-signal power ratio, > 0 (higher: less ringing, less "
      "sharpening)",
      kPositive, [](auto& s) -> auto& { return s.enhance.noise_to_signal; }));
  keys.push_back(int_key(
      "Enhance.tilesX", "tiles across the image, each with its own kernel, >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.enhance.tiles_x; }));
  keys.push_back(int_key(
      "Enhance.tilesY", "tiles down the image, >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.enhance.tiles_y; }));
  keys.push_back(real_key(
      "Enhance.fallbackDepth", {}, "depth assumed where a tile has none (m), > 0", kPositive,
      [](auto& s) -> auto& { return s.enhance.fallback_depth_m; }));
  return keys;
}

}  // namespace stillslam
