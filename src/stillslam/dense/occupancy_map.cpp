#include "stillslam/dense/occupancy_map.hpp"

#include <octomap/OcTree.h>

#include <fstream>

#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {

OccupancyMap::OccupancyMap(const DenseSettings& settings, const PinholeCamera& camera)
    : tree_(std::make_unique<octomap::OcTree>(settings.octomap_resolution)),
      camera_(camera),
      pixel_step_(settings.octomap_pixel_step) {}

OccupancyMap::OccupancyMap(std::unique_ptr<octomap::OcTree> tree) : tree_(std::move(tree)) {}

OccupancyMap::~OccupancyMap() = default;

OccupancyMap OccupancyMap::read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw Error(file, "cannot be opened");
  }
  auto tree = std::make_unique<octomap::OcTree>(0.1);  // the file's resolution replaces it
  if (!tree->readBinary(in)) {
    throw Error(file, "is not an OctoMap binary (.bt) file");
  }
  return OccupancyMap(std::move(tree));
}

void OccupancyMap::insert(const DenseFrame& frame) {
  const SE3& pose = frame.camera_to_world;
  octomap::Pointcloud cloud;
  for (int v = 0; v < frame.depth.rows; v += pixel_step_) {
    const auto* depth = frame.depth.ptr<float>(v);
    for (int u = 0; u < frame.depth.cols; u += pixel_step_) {
      if (depth[u] <= 0.0F) {
        continue;
      }
      const Eigen::Vector3d world = pose * camera_.unproject({u, v}, depth[u]);
      cloud.push_back(static_cast<float>(world.x()), static_cast<float>(world.y()),
                      static_cast<float>(world.z()));
    }
  }
  const Eigen::Vector3d& centre = pose.translation();
  // discretize: one ray per end cell, not per pixel (the same update, far fewer traversals).
  tree_->insertPointCloud(
      cloud,
      octomap::point3d(static_cast<float>(centre.x()), static_cast<float>(centre.y()),
                       static_cast<float>(centre.z())),
      -1.0, false, true);
}

bool OccupancyMap::occupied(const Eigen::Vector3d& world_point) const {
  const octomap::OcTreeNode* node =
      tree_->search(world_point.x(), world_point.y(), world_point.z());
  return node != nullptr && tree_->isNodeOccupied(node);
}

std::size_t OccupancyMap::occupied_leaves() const {
  std::size_t count = 0;
  for (auto leaf = tree_->begin_leafs(); leaf != tree_->end_leafs(); ++leaf) {
    count += tree_->isNodeOccupied(*leaf) ? 1 : 0;
  }
  return count;
}

double OccupancyMap::resolution() const {
  return tree_->getResolution();
}

void OccupancyMap::write(const std::filesystem::path& file) {
  tree_->prune();
  write_file_atomically(file, [this, &file](std::ostream& out) {
    if (!tree_->writeBinary(out)) {
      throw Error(file, "the OctoMap could not be written");
    }
  });
}

}  // namespace stillslam
