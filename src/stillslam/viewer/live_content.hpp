#pragma once
// The viewer's content during `run --viewer`: the board's latest snapshots, turned into JSON and
// JPEG on the server's threads. One JPEG per frame snapshot, however many pages ask for it.
#include <mutex>
#include <optional>
#include <string>

#include "stillslam/geometry/stamped_pose.hpp"
#include "stillslam/viewer/viewer_content.hpp"
#include "stillslam/viewer/viewer_settings.hpp"

namespace stillslam {

class LiveContent final : public ViewerContent {
 public:
  // `ground_truth_positions`: ground_truth_positions_json of the dataset's ground truth.
  LiveContent(const SnapshotBoard& board, const ViewerSettings& settings, std::string title,
              nlohmann::json ground_truth_positions);

  [[nodiscard]] nlohmann::json info() const override;
  [[nodiscard]] std::optional<nlohmann::json> frame(
      std::optional<std::size_t> index) const override;
  [[nodiscard]] std::optional<std::string> frame_jpeg(
      std::optional<std::size_t> index) const override;
  [[nodiscard]] nlohmann::json frames() const override { return nlohmann::json::array(); }
  [[nodiscard]] nlohmann::json map() const override;
  [[nodiscard]] nlohmann::json ground_truth() const override { return ground_truth_; }
  [[nodiscard]] SnapshotVersions wait_for_change(const SnapshotVersions& seen,
                                                 std::chrono::milliseconds timeout) const override {
    return board_.wait_for_change(seen, timeout);
  }

 private:
  const SnapshotBoard& board_;
  ViewerSettings settings_;
  std::string title_;
  nlohmann::json ground_truth_;
  mutable std::mutex jpeg_mutex_;
  mutable std::shared_ptr<const FrameSnapshot> jpeg_of_;  // the snapshot jpeg_ shows
  mutable std::string jpeg_;
};

// Camera centres of a trajectory, flat [x, y, z, ...] (the page's lines).
[[nodiscard]] nlohmann::json trajectory_positions_json(const Trajectory& trajectory);
// The ground truth's camera centres in the estimate's world: the ground-truth pose nearest to
// `timestamp` is put on `estimate_pose` (the estimate's pose then), so both lines start
// together; a drawing aid, not the ATE alignment.
[[nodiscard]] nlohmann::json ground_truth_positions_json(const Trajectory& ground_truth,
                                                         double timestamp,
                                                         const SE3& estimate_pose);

}  // namespace stillslam
