// The keys of the dense map built after a run (dense/): on/off, TSDF and OctoMap resolution,
// depth range and how far the dynamic masks are grown.
#include <string>

#include "stillslam/settings/setting_key_builders.hpp"

namespace stillslam {

std::vector<SettingKey> dense_setting_keys() {
  using namespace setting_keys;  // NOLINT(google-build-using-namespace): the table's vocabulary
  std::vector<SettingKey> keys;
  keys.push_back(flag_key(
      "Dense.enabled",
      "1 = after the run, fuse the keyframes' depth (without their dynamic masks) into a TSDF "
      "and an OctoMap and write dense_map.ply and dense_map.bt (as run --dense-map); 0 = off "
      "(default)",
      [](auto& s) -> auto& { return s.dense.enabled; }));
  keys.push_back(real_key(
      "Dense.voxelSize", {}, "TSDF voxel edge (m), > 0", kPositive,
      [](auto& s) -> auto& { return s.dense.voxel_size; }));
  keys.push_back(real_key(
      "Dense.truncation", {}, "TSDF truncation distance (m), > 0", kPositive,
      [](auto& s) -> auto& { return s.dense.truncation; }));
  keys.push_back(real_key(
      "Dense.maxDepth", {}, "depth beyond this (m) is left out of the dense map, > 0", kPositive,
      [](auto& s) -> auto& { return s.dense.max_depth; }));
  keys.push_back(int_key(
      "Dense.maxWeight", "observations a TSDF voxel averages at most, >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.dense.max_weight; }));
  keys.push_back(real_key(
      "Dense.octomapResolution", {}, "OctoMap leaf edge (m), > 0", kPositive,
      [](auto& s) -> auto& { return s.dense.octomap_resolution; }));
  keys.push_back(int_key(
      "Dense.octomapPixelStep",
      "every n-th pixel in each direction is inserted into the OctoMap, >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.dense.octomap_pixel_step; }));
  keys.push_back(int_key(
      "Dense.maskDilation",
      "pixels the dynamic masks are grown by before their depth is removed, >= 0", kNonNegative,
      [](auto& s) -> auto& { return s.dense.mask_dilation_px; }));
  keys.push_back(flag_key(
      "Dense.freeSpaceCheck",
      "1 = leave out depth readings that other keyframes see through (transient: what moved), "
      "alongside the dynamic masks (default); 0 = the dynamic masks alone",
      [](auto& s) -> auto& { return s.dense.free_space.enabled; }));
  keys.push_back(int_key(
      "Dense.freeSpaceViews",
      "other keyframes that must see through a reading for it to be left out, >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.dense.free_space.min_views; }));
  keys.push_back(int_key(
      "Dense.freeSpaceWitnesses",
      "keyframes each keyframe is checked against (those seeing most of it), >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.dense.free_space.max_witnesses; }));
  keys.push_back(real_key(
      "Dense.freeSpaceOverlap", {},
      "share of a keyframe's points another must see to be checked against, in [0, 1]",
      kUnitInterval, [](auto& s) -> auto& { return s.dense.free_space.min_overlap; }));
  keys.push_back(real_key(
      "Dense.freeSpaceMargin", {},
      "metres a witness's reading must lie behind a point (plus the noise term) to see "
      "through it, >= 0",
      kNonNegativeReal, [](auto& s) -> auto& { return s.dense.free_space.margin; }));
  keys.push_back(real_key(
      "Dense.freeSpaceSigmas", {},
      "depth-noise sigmas (at the witness's depth) added to Dense.freeSpaceMargin, >= 0",
      kNonNegativeReal, [](auto& s) -> auto& { return s.dense.free_space.noise_sigmas; }));
  keys.push_back(int_key(
      "Dense.freeSpaceWindow",
      "pixels around a projection whose nearest witness reading is compared, >= 0", kNonNegative,
      [](auto& s) -> auto& { return s.dense.free_space.window_px; }));
  keys.push_back(int_key(
      "Dense.freeSpacePixelStep", "the free-space check runs on every n-th pixel each way, >= 1",
      kAtLeastOne, [](auto& s) -> auto& { return s.dense.free_space.pixel_step; }));
  keys.push_back(flag_key(
      "Dense.spreadMask",
      "1 = grow each keyframe's dynamic mask over the depth-continuous pixels next to it "
      "before its depth is removed (default); 0 = the mask as tracking drew it",
      [](auto& s) -> auto& { return s.dense.mask_spread.enabled; }));
  keys.push_back(int_key(
      "Dense.spreadRadius", "at most this many pixels of growth from the dynamic mask, >= 0",
      kNonNegative, [](auto& s) -> auto& { return s.dense.mask_spread.radius_px; }));
  keys.push_back(real_key(
      "Dense.spreadStep", {},
      "share of the depth two neighbouring readings may differ by to be one surface for the "
      "mask's spread, > 0",
      kPositive, [](auto& s) -> auto& { return s.dense.mask_spread.step_relative; }));
  keys.push_back(real_key(
      "Dense.spreadBand", {},
      "metres from a mask region's reference depth (its near part) within which its spread "
      "starts and reaches, > 0",
      kPositive, [](auto& s) -> auto& { return s.dense.mask_spread.band; }));
  keys.push_back(flag_key(
      "Dense.writeMasks",
      "1 = also write each keyframe's fusion mask (dense_masks/: its tracking mask and the "
      "depth left out of the map), for dense_people_bench; 0 = not (default)",
      [](auto& s) -> auto& { return s.dense.write_masks; }));
  return keys;
}

}  // namespace stillslam
