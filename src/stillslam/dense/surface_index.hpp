#pragma once
// Which of a set of world points lie on the dense map's surface: the surface points hashed into
// cells, so "is there a surface point within r of p" looks at 27 cells.
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "stillslam/dense/tsdf_surface.hpp"

namespace stillslam {

class SurfaceIndex {
 public:
  // `cell` (m) must be at least the largest radius asked about.
  SurfaceIndex(const SurfaceCloud& cloud, double cell);

  [[nodiscard]] bool near(const Eigen::Vector3d& point, double radius) const;

 private:
  [[nodiscard]] std::int64_t key(std::int64_t x, std::int64_t y, std::int64_t z) const;

  double cell_;
  std::vector<Eigen::Vector3f> points_;
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells_;
};

}  // namespace stillslam
