#include "stillslam/dense/people_in_map.hpp"

namespace stillslam {

double PeopleInMap::occupied_share() const {
  return points == 0 ? 0.0 : static_cast<double>(in_occupied_leaf) / static_cast<double>(points);
}

double PeopleInMap::surface_share() const {
  return points == 0 ? 0.0 : static_cast<double>(on_surface) / static_cast<double>(points);
}

PeopleInMap people_in_map(const KeyframeImages& images, const Trajectory& keyframes,
                          const GroundTruthMasks& masks, const OccupancyMap& occupancy,
                          const SurfaceIndex& surface, const PinholeCamera& camera,
                          const DenseSettings& settings) {
  PeopleInMap found;
  for (const StampedPose& keyframe : keyframes) {
    const cv::Mat mask = masks.load(keyframe.timestamp);
    if (mask.empty()) {
      continue;
    }
    const std::optional<RgbdFrame> frame = images.load(keyframe.timestamp);
    if (!frame) {
      continue;
    }
    ++found.keyframes;
    for (int v = 0; v < mask.rows; ++v) {
      const auto* moving = mask.ptr<std::uint8_t>(v);
      const auto* depth = frame->depth.ptr<float>(v);
      for (int u = 0; u < mask.cols; ++u) {
        if (moving[u] == 0 || depth[u] <= 0.0F || depth[u] > settings.max_depth) {
          continue;
        }
        const Eigen::Vector3d world = keyframe.pose * camera.unproject({u, v}, depth[u]);
        ++found.points;
        found.in_occupied_leaf += occupancy.occupied(world) ? 1 : 0;
        found.on_surface += surface.near(world, settings.voxel_size) ? 1 : 0;
      }
    }
  }
  return found;
}

}  // namespace stillslam
