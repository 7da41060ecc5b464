#pragma once
// The viewer's content for `stillslam view RUN_DIR`: a finished run's files (stats.json,
// trajectory.txt, map.json, groundtruth.txt when there), read once at start. Frames are served
// by number; nothing a request says reaches the file system.
#include <filesystem>
#include <map>

#include "stillslam/geometry/stamped_pose.hpp"
#include "stillslam/viewer/viewer_content.hpp"

namespace stillslam {

class RecordedRun final : public ViewerContent {
 public:
  // Throws Error naming the file that is missing or malformed.
  explicit RecordedRun(const std::filesystem::path& run_dir);

  [[nodiscard]] nlohmann::json info() const override;
  [[nodiscard]] std::optional<nlohmann::json> frame(
      std::optional<std::size_t> index) const override;
  [[nodiscard]] std::optional<std::string> frame_jpeg(
      std::optional<std::size_t> /*index*/) const override {
    return std::nullopt;  // a run keeps no images
  }
  [[nodiscard]] nlohmann::json frames() const override { return frames_; }
  [[nodiscard]] nlohmann::json map() const override { return map_; }
  [[nodiscard]] nlohmann::json ground_truth() const override { return ground_truth_; }
  // Nothing changes: waits out the timeout (an event stream then only keeps alive).
  [[nodiscard]] SnapshotVersions wait_for_change(const SnapshotVersions& seen,
                                                 std::chrono::milliseconds timeout) const override;

 private:
  std::string title_;
  nlohmann::json frames_;
  std::map<double, SE3> poses_;  // trajectory.txt by timestamp
  nlohmann::json map_;
  nlohmann::json ground_truth_;
};

}  // namespace stillslam
