#include "stillslam/dense/people_in_map.hpp"

#include <array>

#include <opencv2/imgproc.hpp>

#include "stillslam/dense/fusion_masks.hpp"

namespace stillslam {
namespace {

// The still scene is sampled on every kStaticStep-th pixel each way: a quarter of a keyframe's
// ~300,000 pixels is still ~75,000 points per keyframe, far more than a share needs.
constexpr int kStaticStep = 2;

double share(std::size_t part, std::size_t whole) {
  return whole == 0 ? 0.0 : static_cast<double>(part) / static_cast<double>(whole);
}

// Why a keyframe's person pixel could have entered the map, from its fusion mask.
class OriginJudge {
 public:
  // `people`: the ground-truth mask (0 = still, k = person k); `in_range`: pixels with depth in
  // the map's range; `fusion`: the keyframe's fusion mask.
  OriginJudge(const cv::Mat& people, const cv::Mat& in_range, const cv::Mat& fusion) {
    const cv::Mat left_out = (fusion & kLeftOut) != 0;
    // Distance to the nearest left-out pixel: distanceTransform measures to the nearest zero.
    cv::distanceTransform(~left_out, distance_, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    left_out_ = left_out;
    std::array<std::size_t, 256> pixels{};
    std::array<std::size_t, 256> masked{};
    for (int v = 0; v < people.rows; ++v) {
      const auto* person = people.ptr<std::uint8_t>(v);
      const auto* range = in_range.ptr<std::uint8_t>(v);
      const auto* bits = fusion.ptr<std::uint8_t>(v);
      for (int u = 0; u < people.cols; ++u) {
        if (person[u] != 0 && range[u] != 0) {
          ++pixels[person[u]];
          masked[person[u]] += (bits[u] & kInTrackingMask) != 0 ? 1 : 0;
        }
      }
    }
    for (std::size_t k = 0; k < pixels.size(); ++k) {
      missed_[k] = static_cast<double>(masked[k]) < kMissedShare * static_cast<double>(pixels[k]);
    }
  }

  void count(int u, int v, std::uint8_t person, PeopleOrigins& origins) const {
    if (left_out_.at<std::uint8_t>(v, u) != 0) {
      ++origins.left_out;
    } else if (missed_[person]) {
      ++origins.missed;
    } else if (distance_.at<float>(v, u) <= static_cast<float>(kRimPx)) {
      ++origins.rim;
    } else {
      ++origins.uncovered;
    }
  }

 private:
  cv::Mat left_out_;
  cv::Mat distance_;
  std::array<bool, 256> missed_{};
};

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
                          const DenseSettings& settings,
                          const std::filesystem::path& fusion_masks_run) {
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
    const cv::Mat fusion = fusion_masks_run.empty()
                               ? cv::Mat()
                               : read_fusion_mask(fusion_masks_run, keyframe.timestamp);
    std::optional<OriginJudge> judge;
    if (!fusion.empty()) {
      ++found.keyframes_with_fusion_masks;
      const auto range = static_cast<float>(settings.max_depth);
      judge.emplace(mask, (frame->depth > 0.0F) & (frame->depth <= range), fusion);
    }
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
        if (occupancy.occupied(world)) {
          ++found.in_occupied_leaf;
          if (judge) {
            judge->count(u, v, moving[u], found.occupied_origins);
          }
        }
        if (surface.near(world, settings.voxel_size)) {
          ++found.on_surface;
          if (judge) {
            judge->count(u, v, moving[u], found.surface_origins);
          }
        }
      }
    }
  }
  return found;
}

}  // namespace stillslam
