#include "stillslam/dense/free_space_check.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "stillslam/camera/depth_noise.hpp"

namespace stillslam {
namespace {

// Readings stand in for "no reading" while the nearest one is taken: farther than any sensor.
constexpr float kNoReading = 1.0e6F;
// The overlap of two views is judged on every kOverlapStride-th pixel each way (~1,200 points
// of a 640 x 480 image): enough to rank views, a small part of the check's cost.
constexpr int kOverlapStride = 16;
// Nearer than this (m) a point is behind or at the witness's camera: no evidence.
constexpr double kMinWitnessDepth = 0.1;

}  // namespace

FreeSpaceCheck::FreeSpaceCheck(const FreeSpaceSettings& settings, const PinholeCamera& camera)
    : settings_(settings), camera_(camera) {}

void FreeSpaceCheck::add_view(const cv::Mat& depth, const SE3& camera_to_world) {
  // The nearest reading within the window: a min filter over the readings alone (a missing
  // reading must not read as the nearest).
  cv::Mat readings = depth.clone();
  readings.setTo(kNoReading, ~(depth > 0.0F));  // also NaN: every comparison with it is false
  cv::Mat nearest;
  const int diameter = 2 * settings_.window_px + 1;
  cv::erode(readings, nearest, cv::getStructuringElement(cv::MORPH_RECT, {diameter, diameter}));
  const int step = settings_.pixel_step;
  cv::Mat grid((depth.rows + step - 1) / step, (depth.cols + step - 1) / step, CV_16UC1);
  for (int v = 0; v < grid.rows; ++v) {
    auto* out = grid.ptr<std::uint16_t>(v);
    const auto* in = nearest.ptr<float>(v * step);
    for (int u = 0; u < grid.cols; ++u) {
      const float z = in[u * step];
      out[u] = z >= kNoReading ? 0 : cv::saturate_cast<std::uint16_t>(z * 1000.0F);
    }
  }
  views_.push_back({std::move(grid), camera_to_world, camera_to_world.inverse()});
}

bool FreeSpaceCheck::sees_through(const View& witness, const Eigen::Vector3d& world) const {
  const Eigen::Vector3d in_witness = witness.world_to_camera * world;
  if (in_witness.z() < kMinWitnessDepth) {
    return false;
  }
  const Eigen::Vector2d pixel = camera_.project(in_witness);
  const int step = settings_.pixel_step;
  const auto u = static_cast<int>(std::lround(pixel.x() / step));
  const auto v = static_cast<int>(std::lround(pixel.y() / step));
  if (u < 0 || v < 0 || u >= witness.nearest_mm.cols || v >= witness.nearest_mm.rows) {
    return false;
  }
  const std::uint16_t reading_mm = witness.nearest_mm.at<std::uint16_t>(v, u);
  if (reading_mm == 0) {
    return false;
  }
  const double reading = reading_mm * 0.001;
  const double margin = settings_.margin + settings_.noise_sigmas * axial_depth_sigma(reading);
  return reading - in_witness.z() > margin;
}

std::vector<std::size_t> FreeSpaceCheck::witnesses(std::size_t view, const cv::Mat& depth) const {
  const SE3& pose = views_.at(view).camera_to_world;
  std::vector<Eigen::Vector3d> sample;
  for (int v = kOverlapStride / 2; v < depth.rows; v += kOverlapStride) {
    for (int u = kOverlapStride / 2; u < depth.cols; u += kOverlapStride) {
      const float z = depth.at<float>(v, u);
      if (z > 0.0F) {
        sample.push_back(pose * camera_.unproject({u, v}, z));
      }
    }
  }
  std::vector<std::pair<double, std::size_t>> ranked;  // (-share, view): best first
  for (std::size_t other = 0; other < views_.size() && !sample.empty(); ++other) {
    if (other == view) {
      continue;
    }
    std::size_t seen = 0;
    for (const Eigen::Vector3d& world : sample) {
      const Eigen::Vector3d in_other = views_[other].world_to_camera * world;
      seen +=
          in_other.z() >= kMinWitnessDepth && camera_.is_inside(camera_.project(in_other)) ? 1 : 0;
    }
    const double share = static_cast<double>(seen) / static_cast<double>(sample.size());
    if (share >= settings_.min_overlap && seen > 0) {
      ranked.emplace_back(-share, other);
    }
  }
  std::sort(ranked.begin(), ranked.end());
  std::vector<std::size_t> chosen;
  for (const auto& [share, other] : ranked) {
    if (chosen.size() >= static_cast<std::size_t>(settings_.max_witnesses)) {
      break;
    }
    chosen.push_back(other);
  }
  return chosen;
}

cv::Mat FreeSpaceCheck::transient_mask(std::size_t view, const cv::Mat& depth) const {
  const std::vector<std::size_t> chosen = witnesses(view, depth);
  const int step = settings_.pixel_step;
  cv::Mat grid((depth.rows + step - 1) / step, (depth.cols + step - 1) / step, CV_8UC1,
               cv::Scalar(0));
  if (chosen.size() >= static_cast<std::size_t>(settings_.min_views)) {
    const SE3& pose = views_.at(view).camera_to_world;
    for (int gv = 0; gv < grid.rows; ++gv) {
      const auto* row = depth.ptr<float>(gv * step);
      auto* flagged = grid.ptr<std::uint8_t>(gv);
      for (int gu = 0; gu < grid.cols; ++gu) {
        const float z = row[gu * step];
        if (!(z > 0.0F)) {
          continue;
        }
        const Eigen::Vector3d world = pose * camera_.unproject({gu * step, gv * step}, z);
        int through = 0;
        for (const std::size_t witness : chosen) {
          through += sees_through(views_[witness], world) ? 1 : 0;
          if (through >= settings_.min_views) {
            flagged[gu] = 255;
            break;
          }
        }
      }
    }
    cv::morphologyEx(grid, grid, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  }
  cv::Mat mask;
  cv::resize(grid, mask, {grid.cols * step, grid.rows * step}, 0.0, 0.0, cv::INTER_NEAREST);
  return mask(cv::Rect(0, 0, depth.cols, depth.rows)).clone();
}

}  // namespace stillslam
