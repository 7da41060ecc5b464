#include "stillslam/dense/people_in_map.hpp"

namespace stillslam {
namespace {

// The still scene is sampled on every kStaticStep-th pixel each way: a quarter of a keyframe's
// ~300,000 pixels is still ~75,000 points per keyframe, far more than a share needs.
constexpr int kStaticStep = 2;

double share(std::size_t part, std::size_t whole) {
  return whole == 0 ? 0.0 : static_cast<double>(part) / static_cast<double>(whole);
}

}  // namespace

double PeopleInMap::occupied_share() const {
  return share(in_occupied_leaf, points);
}

double PeopleInMap::surface_share() const {
  return share(on_surface, points);
}

double PeopleInMap::static_surface_share() const {
  return share(static_on_surface, static_points);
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
        if (!(depth[u] > 0.0F) || depth[u] > settings.max_depth) {
          continue;
        }
        const Eigen::Vector3d world = keyframe.pose * camera.unproject({u, v}, depth[u]);
        if (moving[u] == 0) {
          if (u % kStaticStep == 0 && v % kStaticStep == 0) {
            ++found.static_points;
            found.static_on_surface += surface.near(world, settings.voxel_size) ? 1 : 0;
          }
          continue;
        }
        ++found.points;
        found.in_occupied_leaf += occupancy.occupied(world) ? 1 : 0;
        found.on_surface += surface.near(world, settings.voxel_size) ? 1 : 0;
      }
    }
  }
  return found;
}

}  // namespace stillslam
