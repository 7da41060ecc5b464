// The requirement for the adaptive thresholds of paper 000: on real frames they keep more
// well-spread keypoints in low-contrast regions than ORB-SLAM's fixed 20/7.
//
// Low-contrast regions, objectively: split each frame into 32 x 32 px cells and take the cells
// whose grey-value standard deviation is in the frame's lowest quartile. Measured over 20 frames
// from three real datasets (7-Scenes redkitchen, Bonn crowd, TUM fr1/desk and fr3/halfsphere).
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "feature_test_images.hpp"
#include "stillslam/features/orb_extractor.hpp"
#include "support/shared_data.hpp"

namespace stillslam {
namespace {

namespace fs = std::filesystem;

constexpr int kCell = 32;

// Every `stride`-th image of <sequence>/rgb, `count` of them.
std::vector<fs::path> frames_of(const fs::path& sequence, std::size_t count, std::size_t stride) {
  std::vector<fs::path> all;
  for (const auto& entry : fs::directory_iterator(sequence / "rgb")) {
    all.push_back(entry.path());
  }
  std::sort(all.begin(), all.end());
  std::vector<fs::path> picked;
  for (std::size_t i = 0; i < all.size() && picked.size() < count; i += stride) {
    picked.push_back(all[i]);
  }
  return picked;
}

// Cells (row-major index) in the lowest quartile of grey standard deviation.
std::vector<bool> low_contrast_cells(const cv::Mat& grey) {
  const int cols = grey.cols / kCell;
  const int rows = grey.rows / kCell;
  std::vector<double> deviation(static_cast<std::size_t>(cols * rows));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      cv::Scalar mean;
      cv::Scalar stddev;
      cv::meanStdDev(grey(cv::Rect(c * kCell, r * kCell, kCell, kCell)), mean, stddev);
      deviation[static_cast<std::size_t>(r * cols + c)] = stddev[0];
    }
  }
  std::vector<double> sorted = deviation;
  std::sort(sorted.begin(), sorted.end());
  const double quartile = sorted[sorted.size() / 4];
  std::vector<bool> low(deviation.size());
  for (std::size_t i = 0; i < deviation.size(); ++i) {
    low[i] = deviation[i] <= quartile;
  }
  return low;
}

struct LowContrastCount {
  int keypoints = 0;      // keypoints inside low-contrast cells
  int covered_cells = 0;  // low-contrast cells holding at least one keypoint
};

LowContrastCount count_in(const OrbFeatures& features, const std::vector<bool>& low, int cols,
                          int rows) {
  std::vector<int> per_cell(low.size(), 0);
  LowContrastCount count;
  for (const cv::KeyPoint& kp : features.keypoints) {
    const int c = static_cast<int>(kp.pt.x) / kCell;
    const int r = static_cast<int>(kp.pt.y) / kCell;
    if (c >= cols || r >= rows) {
      continue;
    }
    const auto cell = static_cast<std::size_t>(r * cols + c);
    if (low[cell]) {
      ++count.keypoints;
      count.covered_cells += per_cell[cell]++ == 0 ? 1 : 0;
    }
  }
  return count;
}

TEST(AdaptiveThresholds, KeepMoreWellSpreadKeypointsInLowContrastRegionsOfRealFrames) {
  STILLSLAM_REQUIRE_SHARED(data, "data");
  std::vector<fs::path> frames;
  for (const auto& [sequence, count, stride] :
       {std::tuple{"7scenes_redkitchen_f000-599", 7U, 85U},
        std::tuple{"bonn_crowd_f000-399", 7U, 57U},
        std::tuple{"tum/rgbd_dataset_freiburg1_desk_9frames", 3U, 4U},
        std::tuple{"tum/rgbd_dataset_freiburg3_walking_halfsphere_10rgb_only", 3U, 4U}}) {
    const auto picked = frames_of(data / sequence, count, stride);
    frames.insert(frames.end(), picked.begin(), picked.end());
  }
  ASSERT_EQ(frames.size(), 20U);

  OrbExtractorSettings adaptive_settings;
  adaptive_settings.threshold_mode = FastThresholdMode::adaptive;
  const OrbExtractor fixed;
  const OrbExtractor adaptive(adaptive_settings);

  LowContrastCount fixed_total;
  LowContrastCount adaptive_total;
  int frames_with_more = 0;
  int low_cells_total = 0;
  for (const fs::path& file : frames) {
    const cv::Mat grey = test::read_grey(file);
    const std::vector<bool> low = low_contrast_cells(grey);
    const int cols = grey.cols / kCell;
    const int rows = grey.rows / kCell;
    low_cells_total += static_cast<int>(std::count(low.begin(), low.end(), true));
    const OrbFeatures f = fixed.extract(grey);
    const OrbFeatures a = adaptive.extract(grey);
    const LowContrastCount fc = count_in(f, low, cols, rows);
    const LowContrastCount ac = count_in(a, low, cols, rows);
    fixed_total.keypoints += fc.keypoints;
    fixed_total.covered_cells += fc.covered_cells;
    adaptive_total.keypoints += ac.keypoints;
    adaptive_total.covered_cells += ac.covered_cells;
    frames_with_more += ac.keypoints > fc.keypoints ? 1 : 0;
    std::cout << file.parent_path().parent_path().filename().string() << "/"
              << file.filename().string() << ": T_g " << a.global_fast_threshold
              << ", low-contrast keypoints fixed " << fc.keypoints << " (" << fc.covered_cells
              << " cells) adaptive " << ac.keypoints << " (" << ac.covered_cells
              << " cells); total fixed " << f.size() << " adaptive " << a.size() << "\n";
  }
  std::cout << "20 frames, " << low_cells_total << " low-contrast cells: fixed "
            << fixed_total.keypoints << " keypoints in " << fixed_total.covered_cells
            << " cells, adaptive " << adaptive_total.keypoints << " keypoints in "
            << adaptive_total.covered_cells << " cells; adaptive more on " << frames_with_more
            << " frames\n";
  RecordProperty("fixed_low_contrast_keypoints", fixed_total.keypoints);
  RecordProperty("adaptive_low_contrast_keypoints", adaptive_total.keypoints);
  RecordProperty("fixed_low_contrast_cells", fixed_total.covered_cells);
  RecordProperty("adaptive_low_contrast_cells", adaptive_total.covered_cells);

  EXPECT_GT(adaptive_total.keypoints, fixed_total.keypoints);
  EXPECT_GT(adaptive_total.covered_cells, fixed_total.covered_cells);
  EXPECT_GE(frames_with_more, 15);
}

}  // namespace
}  // namespace stillslam
