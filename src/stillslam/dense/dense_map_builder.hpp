#pragma once
// The dense map of a finished run: every final keyframe's depth, without its dynamic mask,
// fused at its final (bundle-adjusted) pose into a TSDF (the surface, dense_map.ply: points,
// normals, colours) and an OctoMap (occupied and free space, dense_map.bt). A thin
// orchestrator over keyframe_images, FreeSpaceCheck, static_depth, TsdfSurface, OccupancyMap and
// SurfaceColouring.
#include <filesystem>
#include <vector>

#include "stillslam/dense/dense_settings.hpp"
#include "stillslam/interface/rgbd_tracker.hpp"
#include "stillslam/io/frame_sequence.hpp"
#include "stillslam/map/camera_rig.hpp"

namespace stillslam {

struct DenseMapReport {
  std::size_t keyframes = 0;         // fused
  std::size_t masked_keyframes = 0;  // of them, with a dynamic mask
  // Of them, with readings the free-space check left out, and how many pixels it left out
  // (before Dense.maskDilation grows them).
  std::size_t transient_keyframes = 0;
  std::size_t transient_pixels = 0;
  std::size_t surface_points = 0;
  std::size_t coloured_points = 0;  // of them, seen by a keyframe (the others are grey)
  std::size_t occupied_leaves = 0;
  double witness_seconds = 0.0;  // reading every depth image for the free-space check
  double fuse_seconds = 0.0;     // reading the images again, masks and check, TSDF and OctoMap
  // Per keyframe, medians (ms): reading its images, its removed pixels (dynamic mask, free-space
  // check, dilation), the TSDF update, the OctoMap's.
  double read_ms_median = 0.0;
  double mask_ms_median = 0.0;
  double tsdf_ms_median = 0.0;
  double octomap_ms_median = 0.0;
  double colour_seconds = 0.0;  // reading them once more, colouring the surface points
  double write_seconds = 0.0;   // surface extraction, PLY and .bt
  double total_seconds = 0.0;
  double resident_before_mib = 0.0;  // the process before the dense step
  double peak_resident_mib = 0.0;    // its peak during the step (0 when the kernel cannot say)
};

// Writes `out`/dense_map.ply and `out`/dense_map.bt. Throws Error naming the dataset when it
// has no depth, or when no keyframe could be read.
DenseMapReport build_dense_map(const FrameSequence& frames,
                               const std::vector<KeyframeRecord>& keyframes, const CameraRig& rig,
                               const DenseSettings& settings, const std::filesystem::path& out);

// The report as JSON (dense_map.json beside the map), written atomically.
void write_dense_map_report(const std::filesystem::path& file, const DenseMapReport& report);

}  // namespace stillslam
