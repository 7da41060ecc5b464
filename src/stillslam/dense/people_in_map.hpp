#pragma once
// How much of the people the dense map kept: the ground-truth moving pixels of each keyframe
// (dynaug's or synth's masks) with depth in the map's range, back-projected with the
// keyframe's estimated pose (the pose its depth was fused with, so a point that entered the map
// is found exactly where it went in, whatever the tracking error), and looked up in the
// OctoMap (inside an occupied leaf) and on the TSDF surface (a surface point within one voxel).
// And how much of the still scene the map kept: the keyframes' other pixels with depth in range
// (every 2nd pixel each way), back-projected the same way, that find a surface point within
// one voxel; what a cleaning step carves off static surfaces shows as a lower share.
// With the run's fusion masks (dense/fusion_masks.hpp, Dense.writeMasks) it also says where the
// people's points that stayed came from, judged in the keyframe each point is a pixel of.
#include <cstddef>
#include <filesystem>
#include <vector>

#include "stillslam/dense/keyframe_images.hpp"
#include "stillslam/dense/occupancy_map.hpp"
#include "stillslam/dense/surface_index.hpp"
#include "stillslam/geometry/stamped_pose.hpp"
#include "stillslam/io/ground_truth_masks.hpp"

namespace stillslam {

// The people's points found in the map, by what their own keyframe did with them.
struct PeopleOrigins {
  // Fused, and tracking's mask held (almost) none of this person in this keyframe: a detector
  // miss, the whole person fused.
  std::size_t missed = 0;
  // Fused, within kRimPx of the keyframe's left-out pixels: the person was masked, not to the
  // outline (mask edge, depth edge).
  std::size_t rim = 0;
  // Fused, farther from them: the person was masked, but not this part of them.
  std::size_t uncovered = 0;
  // Not fused by its keyframe: another keyframe put something there, or it touches a still
  // surface (feet on the floor), within a voxel of it.
  std::size_t left_out = 0;

  [[nodiscard]] std::size_t total() const { return missed + rim + uncovered + left_out; }
};

// The rim's width (px) beyond the left-out pixels: twice Dense.maskDilation's default, so a mask
// a little short of the outline counts as rim and a missing limb does not.
inline constexpr int kRimPx = 8;
// A person counts as missed in a keyframe when tracking's mask covers less than this share of
// their pixels there (a sliver of an overlapping mask is not a detection of them).
inline constexpr double kMissedShare = 0.05;

struct PeopleInMap {
  std::size_t keyframes = 0;  // with a ground-truth mask
  std::size_t points = 0;     // moving pixels with depth in range
  std::size_t in_occupied_leaf = 0;
  std::size_t on_surface = 0;
  std::size_t static_points = 0;  // not moving, with depth in range, sampled
  std::size_t static_on_surface = 0;
  // With fusion masks: the keyframes that had one, and the origins of the points found.
  std::size_t keyframes_with_fusion_masks = 0;
  PeopleOrigins occupied_origins;
  PeopleOrigins surface_origins;

  [[nodiscard]] double occupied_share() const;
  [[nodiscard]] double surface_share() const;
  [[nodiscard]] double static_surface_share() const;
};

// `fusion_masks_run`: the run folder whose dense_masks/ give the origins (empty: none).
[[nodiscard]] PeopleInMap people_in_map(const KeyframeImages& images, const Trajectory& keyframes,
                                        const GroundTruthMasks& masks,
                                        const OccupancyMap& occupancy, const SurfaceIndex& surface,
                                        const PinholeCamera& camera, const DenseSettings& settings,
                                        const std::filesystem::path& fusion_masks_run = {});

}  // namespace stillslam
