#pragma once
// The frames report.html shows as a strip: Report.thumbnails of a run's frames, evenly spaced,
// drawn as the viewer's frame view draws them (kept keypoints green, rejected red, the moving
// objects' mask and boxes) while the run has them. Written as the run goes, each file
// atomically: OUT/thumbnails/NNNNNN.jpg and their list OUT/thumbnails.json, so a killed run
// leaves the pictures it reached, listed.
#include <cstddef>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "stillslam/report/report_settings.hpp"
#include "stillslam/system/frame_observer.hpp"

namespace stillslam {

struct ThumbnailFiles {
  static constexpr const char* index = "thumbnails.json";
  static constexpr const char* folder = "thumbnails";
};

// Positions (0-based within a run of `count` frames) of `wanted` evenly spaced frames, the first
// and the last included; all of them when the run has fewer.
[[nodiscard]] std::vector<std::size_t> evenly_spaced(std::size_t count, std::size_t wanted);

class FrameThumbnails final : public FrameObserver {
 public:
  // Creates OUT/thumbnails/; throws Error naming it when that fails.
  FrameThumbnails(std::filesystem::path out_dir, const ReportSettings& settings);

  void run_started(const FrameRange& range) override;
  // A frame at or past the next chosen one is drawn (a chosen frame that was skipped or
  // dropped is replaced by the next one tracked).
  void frame_tracked(const RgbdFrame& frame, const TrackingResult& result,
                     const FrameRecord& record, const RgbdTracker& tracker) override;

  // thumbnails.json's content: {"thumbnails": [{"file", "index", "timestamp", "state",
  // "kept", "rejected" (null without keypoint rejection), "dynamic_frame", "width", "height"}]}.
  [[nodiscard]] nlohmann::json index() const;

 private:
  // Draws the frame and writes its picture and the updated list.
  void keep(const RgbdFrame& frame, const TrackingResult& result, const FrameRecord& record);

  std::filesystem::path out_dir_;
  ReportSettings settings_;
  std::vector<std::size_t> chosen_;  // dataset frame indices, ascending
  std::size_t next_ = 0;             // into chosen_
  nlohmann::json entries_ = nlohmann::json::array();
};

}  // namespace stillslam
