#pragma once
// Point clouds with normals and colours as binary little-endian PLY (x y z nx ny nz red green
// blue), the format MeshLab, CloudCompare, Open3D and PCL read.
#include <filesystem>

#include "stillslam/dense/tsdf_surface.hpp"

namespace stillslam {

// Written atomically; `cloud.colours` may be empty (grey is written).
void write_ply(const std::filesystem::path& file, const SurfaceCloud& cloud);

// Reads what write_ply writes; throws Error naming the file for anything else (another layout,
// ASCII, truncated).
[[nodiscard]] SurfaceCloud read_ply(const std::filesystem::path& file);

}  // namespace stillslam
