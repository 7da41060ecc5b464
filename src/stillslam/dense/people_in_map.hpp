#pragma once
// How much of the people the dense map kept: the ground-truth moving pixels of each keyframe
// (dynaug's or synth's masks) with depth in the map's range, back-projected with the
// keyframe's estimated pose (the pose its depth was fused with, so a point that entered the map
// is found exactly where it went in, whatever the tracking error), and looked up in the
// OctoMap (inside an occupied leaf) and on the TSDF surface (a surface point within one voxel).
// And how much of the still scene the map kept: the keyframes' other pixels with depth in range
// (every 2nd pixel each way), back-projected the same way, that find a surface point within
// one voxel; what a cleaning step carves off static surfaces shows as a lower share.
#include <cstddef>
#include <vector>

#include "stillslam/dense/keyframe_images.hpp"
#include "stillslam/dense/occupancy_map.hpp"
#include "stillslam/dense/surface_index.hpp"
#include "stillslam/geometry/stamped_pose.hpp"
#include "stillslam/io/ground_truth_masks.hpp"

namespace stillslam {

struct PeopleInMap {
  std::size_t keyframes = 0;  // with a ground-truth mask
  std::size_t points = 0;     // moving pixels with depth in range
  std::size_t in_occupied_leaf = 0;
  std::size_t on_surface = 0;
  std::size_t static_points = 0;  // not moving, with depth in range, sampled
  std::size_t static_on_surface = 0;

  [[nodiscard]] double occupied_share() const;
  [[nodiscard]] double surface_share() const;
  [[nodiscard]] double static_surface_share() const;
};

[[nodiscard]] PeopleInMap people_in_map(const KeyframeImages& images, const Trajectory& keyframes,
                                        const GroundTruthMasks& masks,
                                        const OccupancyMap& occupancy, const SurfaceIndex& surface,
                                        const PinholeCamera& camera, const DenseSettings& settings);

}  // namespace stillslam
