#include "stillslam/dense/surface_index.hpp"

#include <cmath>

namespace stillslam {

SurfaceIndex::SurfaceIndex(const SurfaceCloud& cloud, double cell) : cell_(cell) {
  points_.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const cv::Point3f& p = cloud.points[i];
    points_.emplace_back(p.x, p.y, p.z);
    const auto cx = static_cast<std::int64_t>(std::floor(p.x / cell_));
    const auto cy = static_cast<std::int64_t>(std::floor(p.y / cell_));
    const auto cz = static_cast<std::int64_t>(std::floor(p.z / cell_));
    cells_[key(cx, cy, cz)].push_back(static_cast<std::uint32_t>(i));
  }
}

std::int64_t SurfaceIndex::key(std::int64_t x, std::int64_t y, std::int64_t z) const {
  // 21 bits per axis: +-1M cells, +-20 km at 2 cm.
  constexpr std::int64_t kMask = (std::int64_t{1} << 21) - 1;
  return ((x & kMask) << 42) | ((y & kMask) << 21) | (z & kMask);
}

bool SurfaceIndex::near(const Eigen::Vector3d& point, double radius) const {
  const Eigen::Vector3f p = point.cast<float>();
  const auto cx = static_cast<std::int64_t>(std::floor(point.x() / cell_));
  const auto cy = static_cast<std::int64_t>(std::floor(point.y() / cell_));
  const auto cz = static_cast<std::int64_t>(std::floor(point.z() / cell_));
  const auto squared = static_cast<float>(radius * radius);
  for (std::int64_t dx = -1; dx <= 1; ++dx) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      for (std::int64_t dz = -1; dz <= 1; ++dz) {
        const auto found = cells_.find(key(cx + dx, cy + dy, cz + dz));
        if (found == cells_.end()) {
          continue;
        }
        for (const std::uint32_t i : found->second) {
          if ((points_[i] - p).squaredNorm() <= squared) {
            return true;
          }
        }
      }
    }
  }
  return false;
}

}  // namespace stillslam
