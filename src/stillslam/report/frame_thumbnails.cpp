#include "stillslam/report/frame_thumbnails.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/viewer/frame_picture.hpp"

namespace stillslam {

std::vector<std::size_t> evenly_spaced(std::size_t count, std::size_t wanted) {
  std::vector<std::size_t> positions;
  if (count == 0 || wanted == 0) {
    return positions;
  }
  if (wanted >= count) {
    for (std::size_t i = 0; i < count; ++i) {
      positions.push_back(i);
    }
    return positions;
  }
  if (wanted == 1) {
    return {0};
  }
  const double step = static_cast<double>(count - 1) / static_cast<double>(wanted - 1);
  for (std::size_t i = 0; i < wanted; ++i) {
    positions.push_back(static_cast<std::size_t>(std::lround(step * static_cast<double>(i))));
  }
  return positions;  // distinct: step > 1 when wanted < count
}

FrameThumbnails::FrameThumbnails(std::filesystem::path out_dir, const ReportSettings& settings)
    : out_dir_(std::move(out_dir)), settings_(settings) {
  const auto folder = out_dir_ / ThumbnailFiles::folder;
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) {
    throw Error(folder, "cannot create the thumbnails' folder: " + error.message());
  }
}

void FrameThumbnails::run_started(const FrameRange& range) {
  chosen_.clear();
  next_ = 0;
  entries_ = nlohmann::json::array();
  const std::size_t wanted = static_cast<std::size_t>(std::max(0, settings_.thumbnails));
  for (const std::size_t position : evenly_spaced(range.end - range.first, wanted)) {
    chosen_.push_back(range.first + position);
  }
  // At once, empty: a list an earlier run left in the folder never describes this one.
  write_file_atomically(out_dir_ / ThumbnailFiles::index, index().dump(1));
}

void FrameThumbnails::keep(const RgbdFrame& frame, const TrackingResult& result,
                           const FrameRecord& record) {
  const cv::Mat picture = frame_picture(frame.colour, result.rejection, settings_.thumbnail_width);
  const std::string name = fmt::format("{}/{:06d}.jpg", ThumbnailFiles::folder, frame.index);
  write_file_atomically(out_dir_ / name, jpeg_bytes(picture, settings_.thumbnail_quality));
  nlohmann::json entry = {{"file", name},
                          {"index", frame.index},
                          {"timestamp", frame.timestamp},
                          {"state", to_string(record.state)},
                          {"width", picture.cols},
                          {"height", picture.rows}};
  if (result.rejection) {
    entry["kept"] = result.rejection->kept.size();
    entry["rejected"] = result.rejection->rejected.size();
    entry["dynamic_frame"] = result.rejection->dynamic_frame;
  } else {
    entry["kept"] = record.features;
    entry["rejected"] = nullptr;
    entry["dynamic_frame"] = false;
  }
  entries_.push_back(std::move(entry));
  write_file_atomically(out_dir_ / ThumbnailFiles::index, index().dump(1));
}

void FrameThumbnails::frame_tracked(const RgbdFrame& frame, const TrackingResult& result,
                                    const FrameRecord& record, const RgbdTracker& /*tracker*/) {
  if (next_ >= chosen_.size() || frame.index < chosen_[next_] || frame.colour.empty()) {
    return;
  }
  while (next_ < chosen_.size() && chosen_[next_] <= frame.index) {
    ++next_;
  }
  try {
    keep(frame, result, record);
  } catch (const Error& error) {
    // The pictures are the report's: a full disk ends them, not the run (whose own files then
    // fail with their own error).
    spdlog::warn("no more report thumbnails: {}", error.what());
    next_ = chosen_.size();
  }
}

nlohmann::json FrameThumbnails::index() const {
  return {{"thumbnails", entries_}};
}

}  // namespace stillslam
