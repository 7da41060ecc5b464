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
  keys.push_back(choice_key(
      "Enhance.method",
      "motion = deconvolution by the predicted camera motion (default, no weights needed); "
      "onnx = a learned image-to-image model (Enhance.model)",
      "motion or onnx", [](auto& s) -> auto& { return s.enhance.method; },
      [](const std::string& name) { return deblur_method_from_string(name); }));
  keys.push_back(
      {"Enhance.model",
       {},
       "Enhance.method=onnx: the image-to-image model, an .onnx file (one NCHW "
       "3-channel image in, one of the same shape out; e.g. a DeblurGAN-v2 export)",
       false,
       [](Settings& s, const SettingValue& v) { s.enhance.learned.model = v.as_string(); },
       [](const Settings& s) { return s.enhance.learned.model.string(); }});
  keys.push_back(flag_key(
      "Enhance.modelRgb", "1 = the model takes RGB channel order (default), 0 = BGR",
      [](auto& s) -> auto& { return s.enhance.learned.rgb; }));
  keys.push_back(real_key(
      "Enhance.modelInputScale", {},
      "the model's input is pixel * scale + offset (and its output is mapped back the same "
      "way), > 0; default 1/127.5 (DeblurGAN-v2: [-1, 1])",
      kPositive, [](auto& s) -> auto& { return s.enhance.learned.input_scale; }));
  keys.push_back(real_key(
      "Enhance.modelInputOffset", {}, "see Enhance.modelInputScale; default -1", kAnyReal,
      [](auto& s) -> auto& { return s.enhance.learned.input_offset; }));
  keys.push_back(int_key(
      "Enhance.modelTile",
      "the model runs on tiles of at most this many pixels a side, >= 0 (0 = the whole image)",
      kNonNegative, [](auto& s) -> auto& { return s.enhance.learned.tile_px; }));
  keys.push_back(int_key(
      "Enhance.modelTileOverlap",
      "pixels each tile reaches into its neighbours (only its core is kept), >= 0", kNonNegative,
      [](auto& s) -> auto& { return s.enhance.learned.tile_overlap_px; }));
  keys.push_back(int_key(
      "Enhance.modelSizeMultiple",
      "inputs are padded by mirroring to a multiple of this, >= 1 (DeblurGAN-v2: 32)", kAtLeastOne,
      [](auto& s) -> auto& { return s.enhance.learned.size_multiple; }));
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
  keys.push_back(flag_key(
      "Enhance.refineKernel",
      "1 = each tile's predicted kernel is replaced by the straight streak the tile's cepstrum "
      "shows near it (tiles without one are left alone); 0 = the predicted kernel (default)",
      [](auto& s) -> auto& { return s.enhance.refine_kernel; }));
  keys.push_back(real_key(
      "Enhance.refineMinDip", {},
      "Enhance.refineKernel: the cepstral dip a streak needs, in robust standard deviations "
      "below its ring's median, > 0",
      kPositive, [](auto& s) -> auto& { return s.enhance.streak.min_dip_sigmas; }));
  keys.push_back(real_key(
      "Enhance.maxKernelPx", {}, "predicted motion blur is clipped to this length (px), > 0",
      kPositive, [](auto& s) -> auto& { return s.enhance.max_kernel_px; }));
  keys.push_back(real_key(
      "Enhance.minInlierShare", {},
      "a kernel is drawn from the predicted motion only while the two frames it comes from kept "
      "at least this share of the recent median inliers, in [0, 1] (0 = always)",
      kUnitInterval, [](auto& s) -> auto& { return s.enhance.trust.min_inlier_share; }));
  keys.push_back(int_key(
      "Enhance.inlierHistory", "tracked frames the median inliers is taken over, >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.enhance.trust.history; }));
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
