#pragma once
// What the viewer's server serves, whether a run is live (live_content.hpp) or finished
// (recorded_run.hpp). The server maps fixed routes onto these calls; nothing here takes a path.
#include <chrono>
#include <cstddef>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "stillslam/viewer/snapshot_board.hpp"

namespace stillslam {

class ViewerContent {
 public:
  ViewerContent() = default;
  ViewerContent(const ViewerContent&) = delete;
  ViewerContent& operator=(const ViewerContent&) = delete;
  virtual ~ViewerContent() = default;

  // {"mode": "live" | "recorded", "title", "frames": count (recorded), "images": bool}
  [[nodiscard]] virtual nlohmann::json info() const = 0;
  // The latest frame (live) or frame number `index` of the run (recorded); nullopt when there
  // is none (yet, or out of range).
  [[nodiscard]] virtual std::optional<nlohmann::json> frame(
      std::optional<std::size_t> index) const = 0;
  // The same frame as a JPEG with its keypoints, masks and boxes drawn; nullopt without one.
  [[nodiscard]] virtual std::optional<std::string> frame_jpeg(
      std::optional<std::size_t> index) const = 0;
  // Every frame of a finished run as stats.json lists them; empty for a live run.
  [[nodiscard]] virtual nlohmann::json frames() const = 0;
  // Landmarks, keyframes, covisibility, trajectory and counters (map_snapshot_json).
  [[nodiscard]] virtual nlohmann::json map() const = 0;
  // The dataset's ground-truth camera centres, flat [x, y, z, ...]; empty without one.
  [[nodiscard]] virtual nlohmann::json ground_truth() const = 0;
  // Returns when something newer than `seen` exists or after `timeout`.
  [[nodiscard]] virtual SnapshotVersions wait_for_change(
      const SnapshotVersions& seen, std::chrono::milliseconds timeout) const = 0;
};

}  // namespace stillslam
