#pragma once
// The static scene as a probabilistic occupancy octree (Debian's liboctomap; Hornung et al.,
// OctoMap, Autonomous Robots 2013): each depth pixel is a ray from the camera centre, the cells
// it passes through become more likely free (eq. 2-3, log-odds update with clamping), the cell
// at its end more likely occupied. So a place that was seen empty after something stood there
// is carved again.
#include <cstddef>
#include <filesystem>
#include <memory>

#include <Eigen/Core>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/dense/dense_frame.hpp"

namespace octomap {
class OcTree;
}

namespace stillslam {

class OccupancyMap {
 public:
  OccupancyMap(const DenseSettings& settings, const PinholeCamera& camera);
  ~OccupancyMap();
  OccupancyMap(const OccupancyMap&) = delete;
  OccupancyMap& operator=(const OccupancyMap&) = delete;

  // Reads an OctoMap .bt file; throws Error naming it when it cannot be read.
  static OccupancyMap read(const std::filesystem::path& file);

  // Every settings.octomap_pixel_step-th pixel with depth, as a ray from the camera centre.
  void insert(const DenseFrame& frame);
  [[nodiscard]] bool occupied(const Eigen::Vector3d& world_point) const;
  [[nodiscard]] std::size_t occupied_leaves() const;
  [[nodiscard]] double resolution() const;
  // OctoMap's binary format (.bt: maximum-likelihood occupancy), written atomically.
  void write(const std::filesystem::path& file);

 private:
  explicit OccupancyMap(std::unique_ptr<octomap::OcTree> tree);

  std::unique_ptr<octomap::OcTree> tree_;
  PinholeCamera camera_;
  int pixel_step_ = 1;
};

}  // namespace stillslam
