#include "stillslam/viewer/live_content.hpp"

#include <algorithm>
#include <cmath>

#include "stillslam/viewer/frame_picture.hpp"

namespace stillslam {

nlohmann::json trajectory_positions_json(const Trajectory& trajectory) {
  std::vector<Eigen::Vector3f> positions;
  positions.reserve(trajectory.size());
  for (const StampedPose& pose : trajectory) {
    positions.push_back(pose.pose.translation().cast<float>());
  }
  return positions_json(positions);
}

nlohmann::json ground_truth_positions_json(const Trajectory& ground_truth, double timestamp,
                                           const SE3& estimate_pose) {
  if (ground_truth.empty()) {
    return nlohmann::json::array();
  }
  const auto nearest = std::min_element(
      ground_truth.begin(), ground_truth.end(), [timestamp](const auto& a, const auto& b) {
        return std::abs(a.timestamp - timestamp) < std::abs(b.timestamp - timestamp);
      });
  const SE3 estimate_from_truth = estimate_pose * nearest->pose.inverse();
  Trajectory anchored;
  anchored.reserve(ground_truth.size());
  for (const StampedPose& pose : ground_truth) {
    anchored.push_back({pose.timestamp, estimate_from_truth * pose.pose});
  }
  return trajectory_positions_json(anchored);
}

LiveContent::LiveContent(const SnapshotBoard& board, const ViewerSettings& settings,
                         std::string title, nlohmann::json ground_truth_positions)
    : board_(board),
      settings_(settings),
      title_(std::move(title)),
      ground_truth_(std::move(ground_truth_positions)) {}

nlohmann::json LiveContent::info() const {
  return {{"mode", "live"},
          {"title", title_},
          {"images", true},
          {"finished", board_.versions().finished}};
}

std::optional<nlohmann::json> LiveContent::frame(std::optional<std::size_t> /*index*/) const {
  const auto snapshot = board_.frame();
  if (!snapshot) {
    return std::nullopt;
  }
  return frame_snapshot_json(*snapshot);
}

std::optional<std::string> LiveContent::frame_jpeg(std::optional<std::size_t> /*index*/) const {
  const auto snapshot = board_.frame();
  if (!snapshot || snapshot->colour.empty()) {
    return std::nullopt;
  }
  {
    const std::lock_guard lock(jpeg_mutex_);
    if (jpeg_of_ == snapshot) {
      return jpeg_;
    }
  }
  // Drawn and encoded outside the lock, so a page asking for the picture it already has never
  // waits behind an encoding (two pages asking at once for a new one may both encode it).
  std::string jpeg =
      jpeg_bytes(frame_picture(snapshot->colour, snapshot->rejection, settings_.image_width),
                 settings_.jpeg_quality);
  const std::lock_guard lock(jpeg_mutex_);
  jpeg_ = jpeg;
  jpeg_of_ = snapshot;
  return jpeg;
}

nlohmann::json LiveContent::map() const {
  const auto snapshot = board_.map();
  return snapshot ? map_snapshot_json(*snapshot) : map_snapshot_json(MapSnapshot{});
}

}  // namespace stillslam
