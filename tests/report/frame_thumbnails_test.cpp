// The run's thumbnails for report.html: evenly spaced frames (a skipped one replaced by the next
// tracked), drawn with kept keypoints green and rejected red at Report.thumbnailWidth, listed in
// thumbnails.json with their frame index, timestamp and counts.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "stillslam/report/frame_thumbnails.hpp"
#include "stillslam/util/json_file.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

class NoTracker final : public RgbdTracker {
 public:
  [[nodiscard]] std::string name() const override { return "none"; }
  TrackingResult track(const RgbdFrame& /*frame*/) override { return {}; }
  [[nodiscard]] Trajectory keyframe_trajectory() const override { return {}; }
};

RgbdFrame grey_frame(std::size_t index) {
  RgbdFrame frame;
  frame.index = index;
  frame.timestamp = 100.0 + 0.1 * static_cast<double>(index);
  frame.colour = cv::Mat(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  return frame;
}

// A 9 x 9 block of rejected keypoints round (104, 104), 2 px apart (their dots merge into one
// patch that survives scaling and JPEG), and 4 x 4 kept ones round (490, 390).
TrackingResult rejecting_result() {
  TrackingResult result;
  result.state = TrackingState::ok;
  result.rejection.emplace();
  for (int row = 0; row < 9; ++row) {
    for (int column = 0; column < 9; ++column) {
      result.rejection->rejected.emplace_back(96.0F + 2.0F * column, 96.0F + 2.0F * row);
    }
  }
  for (int row = 0; row < 4; ++row) {
    for (int column = 0; column < 4; ++column) {
      result.rejection->kept.emplace_back(486.0F + 2.0F * column, 386.0F + 2.0F * row);
    }
  }
  result.rejection->dynamic_frame = true;
  return result;
}

TEST(EvenlySpaced, CoversTheRunFromFirstToLastFrame) {
  const auto positions = evenly_spaced(400, 12);
  ASSERT_EQ(positions.size(), 12U);
  EXPECT_EQ(positions.front(), 0U);
  EXPECT_EQ(positions.back(), 399U);
  for (std::size_t i = 1; i < positions.size(); ++i) {
    const std::size_t gap = positions[i] - positions[i - 1];
    EXPECT_TRUE(gap == 36 || gap == 37) << i << ": " << gap;  // 399 / 11 = 36.3
  }
  EXPECT_EQ(evenly_spaced(5, 12), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(evenly_spaced(10, 1), (std::vector<std::size_t>{0}));
  EXPECT_TRUE(evenly_spaced(0, 12).empty());
  EXPECT_TRUE(evenly_spaced(10, 0).empty());
}

TEST(FrameThumbnails, DrawsTheChosenFramesAndListsThem) {
  const test::TempDir dir;
  FrameThumbnails thumbnails(dir.path(), ReportSettings{4, 320, 85});
  thumbnails.run_started({10, 30});  // 20 frames: positions 0, 6, 13, 19
  const NoTracker tracker;
  for (std::size_t index = 10; index < 30; ++index) {
    if (index == 16) {
      continue;  // skipped (a bad frame) or dropped: frame 17 takes its place
    }
    const TrackingResult result = rejecting_result();
    FrameRecord record;
    record.state = result.state;
    thumbnails.frame_tracked(grey_frame(index), result, record, tracker);
  }
  const nlohmann::json list = read_json_file(dir / ThumbnailFiles::index);
  EXPECT_EQ(list, thumbnails.index());
  const auto& entries = list["thumbnails"];
  ASSERT_EQ(entries.size(), 4U) << list.dump(1);
  const std::vector<std::size_t> expected = {10, 17, 23, 29};
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& entry = entries[i];
    EXPECT_EQ(entry["index"], expected[i]);
    EXPECT_DOUBLE_EQ(entry["timestamp"].get<double>(), 100.0 + 0.1 * expected[i]);
    EXPECT_EQ(entry["rejected"], 81);
    EXPECT_EQ(entry["kept"], 16);
    EXPECT_EQ(entry["dynamic_frame"], true);
    EXPECT_EQ(entry["state"], "ok");
    const cv::Mat picture = cv::imread((dir.path() / entry["file"].get<std::string>()).string());
    ASSERT_FALSE(picture.empty()) << entry["file"];
    EXPECT_EQ(picture.cols, 320);  // 640 px scaled to Report.thumbnailWidth
    EXPECT_EQ(picture.rows, 240);
    EXPECT_EQ(entry["width"], 320);
    EXPECT_EQ(entry["height"], 240);
    // The rejected keypoints (at half scale now) are red on the grey frame, the kept ones green.
    const cv::Vec3b rejected = picture.at<cv::Vec3b>(52, 52);
    EXPECT_GT(rejected[2], 200) << "BGR " << rejected;
    EXPECT_LT(rejected[1], 80) << "BGR " << rejected;
    const cv::Vec3b kept = picture.at<cv::Vec3b>(195, 245);
    EXPECT_GT(kept[1], 150) << "BGR " << kept;
    EXPECT_LT(kept[2], 80) << "BGR " << kept;
  }
}

TEST(FrameThumbnails, ListsNoneWhenAskedForNone) {
  const test::TempDir dir;
  FrameThumbnails thumbnails(dir.path(), ReportSettings{0, 320, 85});
  thumbnails.run_started({0, 50});
  const NoTracker tracker;
  thumbnails.frame_tracked(grey_frame(0), rejecting_result(), FrameRecord{}, tracker);
  EXPECT_TRUE(read_json_file(dir / ThumbnailFiles::index)["thumbnails"].empty());
}

}  // namespace
}  // namespace stillslam
