#include "stillslam/features/orb_extractor.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>

#include <tbb/parallel_for.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/features/adaptive_threshold.hpp"
#include "stillslam/features/quadtree_distribution.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {

namespace {

// FAST needs a 3-pixel ring around each candidate, so it finds no corner closer than this to the
// border of the image it runs on.
constexpr int kFastRing = 3;
// Detection window: corners end up >= kOrbEdgeThreshold from the level border.
constexpr int kDetectionBorder = kOrbEdgeThreshold - kFastRing;

void require_positive(int value, const char* key) {
  if (value <= 0) {
    throw Error(std::string(key) + " must be positive, got " + std::to_string(value));
  }
}

bool allowed_by_mask(const cv::Mat& mask, const cv::Point2f& level0) {
  if (mask.empty()) {
    return true;
  }
  const int x = std::clamp(cvRound(level0.x), 0, mask.cols - 1);
  const int y = std::clamp(cvRound(level0.y), 0, mask.rows - 1);
  return mask.at<std::uint8_t>(y, x) != 0;
}

}  // namespace

OrbExtractor::OrbExtractor(OrbExtractorSettings settings, std::optional<PinholeCamera> camera)
    : settings_(settings),
      camera_(std::move(camera)),
      pyramid_(settings.n_levels, settings.scale_factor, settings.n_features),
      pattern_(make_brief_pattern()) {
  require_positive(settings_.ini_th_fast, "ORBextractor.iniThFAST");
  require_positive(settings_.min_th_fast, "ORBextractor.minThFAST");
  require_positive(settings_.cell_size, "ORBextractor.cellSize");
  if (settings_.threshold_mode == FastThresholdMode::adaptive) {
    const AdaptiveThresholdSettings& adaptive = settings_.adaptive;
    require_positive(adaptive.local_window, "ORBextractor.adaptive.localWindow");
    require_positive(adaptive.local_brightest, "ORBextractor.adaptive.localBrightest");
    require_positive(adaptive.local_darkest, "ORBextractor.adaptive.localDarkest");
    require_positive(adaptive.min_threshold, "ORBextractor.adaptive.minThreshold");
    require_positive(adaptive.min_fallback_threshold, "ORBextractor.adaptive.minFallbackThreshold");
    if (adaptive.max_threshold < adaptive.min_threshold) {
      throw Error("ORBextractor.adaptive.maxThreshold must not be below minThreshold");
    }
    if (adaptive.local_weight < 0.0 || adaptive.local_weight > 1.0) {
      throw Error("ORBextractor.adaptive.localWeight must lie in [0, 1], got " +
                  std::to_string(adaptive.local_weight));
    }
  }
}

OrbFeatures OrbExtractor::extract(const cv::Mat& grey, const cv::Mat& mask,
                                  OrbImageCache* cache) const {
  if (grey.empty() || grey.type() != CV_8UC1) {
    throw Error("ORB extraction needs a non-empty 8-bit single-channel image");
  }
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != grey.size())) {
    throw Error("ORB extraction mask must be CV_8UC1 and the image's size");
  }
  const FastThresholdPolicy policy(settings_, grey, mask);
  OrbImageCache local;
  OrbImageCache& reuse = cache != nullptr ? *cache : local;
  const auto levels_count = static_cast<std::size_t>(pyramid_.levels());
  if (reuse.image.data != grey.data || reuse.image.size() != grey.size() ||
      reuse.levels.size() != levels_count) {
    reuse.image = grey;
    reuse.levels = pyramid_.build(grey);
    reuse.blurred.assign(levels_count, cv::Mat());
    reuse.fast_threshold.assign(levels_count, -1);
    reuse.fast_found.assign(levels_count, {});
  }
  std::vector<LevelFeatures> per_level(levels_count);
  tbb::parallel_for(0, pyramid_.levels(), [&](int level) {
    per_level[level] = extract_level(reuse.levels[level], level, mask, policy, reuse);
  });

  OrbFeatures features;
  features.pyramid = pyramid_;
  features.global_fast_threshold = policy.global();
  std::size_t total = 0;
  for (const LevelFeatures& level : per_level) {
    total += level.keypoints.size();
  }
  features.keypoints.reserve(total);
  features.descriptors.create(static_cast<int>(total), kOrbDescriptorBytes, CV_8U);
  int row = 0;
  for (const LevelFeatures& level : per_level) {
    features.keypoints.insert(features.keypoints.end(), level.keypoints.begin(),
                              level.keypoints.end());
    if (!level.keypoints.empty()) {
      level.descriptors.copyTo(
          features.descriptors.rowRange(row, row + static_cast<int>(level.keypoints.size())));
      row += static_cast<int>(level.keypoints.size());
    }
  }
  features.undistorted = undistort(features.keypoints);
  std::vector<int> octaves(features.keypoints.size());
  std::transform(features.keypoints.begin(), features.keypoints.end(), octaves.begin(),
                 [](const cv::KeyPoint& kp) { return kp.octave; });
  features.grid = FeatureGrid(undistorted_bounds(grey.size()), features.undistorted, octaves);
  return features;
}

std::vector<cv::KeyPoint> OrbExtractor::detect_level(const cv::Mat& image, int level,
                                                     const cv::Mat& mask,
                                                     const FastThresholdPolicy& policy,
                                                     OrbImageCache& cache) const {
  const int min_x = kDetectionBorder;
  const int min_y = kDetectionBorder;
  const int max_x = image.cols - kDetectionBorder;
  const int max_y = image.rows - kDetectionBorder;
  if (max_x - min_x <= 2 * kFastRing || max_y - min_y <= 2 * kFastRing) {
    return {};  // level too small to hold a single describable corner
  }
  // Corners can lie in [min + ring, max - ring); that span is cut into cells of about cell_size.
  const int width = max_x - min_x - 2 * kFastRing;
  const int height = max_y - min_y - 2 * kFastRing;
  const int columns = std::max(1, width / settings_.cell_size);
  const int rows = std::max(1, height / settings_.cell_size);
  const int cell_width = (width + columns - 1) / columns;
  const int cell_height = (height + rows - 1) / rows;

  const auto cell_rect = [&](int c, int r) {  // where FAST of cell (c, r) may find corners
    const int x0 = min_x + kFastRing + c * cell_width;
    const int y0 = min_y + kFastRing + r * cell_height;
    return cv::Rect(x0, y0, std::min(cell_width, max_x - kFastRing - x0),
                    std::min(cell_height, max_y - kFastRing - y0));
  };
  std::vector<CellFastThresholds> thresholds(static_cast<std::size_t>(columns * rows));
  int lowest = std::numeric_limits<int>::max();
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      const cv::Rect rect = cell_rect(c, r);
      CellFastThresholds& cell = thresholds[static_cast<std::size_t>(r * columns + c)];
      cell = policy.for_cell(image, {rect.x + rect.width / 2, rect.y + rect.height / 2});
      cell.fallback = std::min(cell.fallback, cell.initial);
      lowest = std::min(lowest, cell.fallback);
    }
  }

  // One FAST pass per level at the lowest threshold any cell may fall back to. With non-maximum
  // suppression, FAST at threshold t finds exactly the corners that FAST at a lower threshold
  // finds with score >= t (a stronger neighbour is a corner at both thresholds, a weaker one never
  // suppresses; the test FastScoreFilterEqualsAHigherThreshold checks this on a real frame), so
  // each cell's rule "corners at its initial threshold, else at its fallback" (ORB-SLAM's) is a
  // filter on the score, without running FAST per cell and per threshold.
  // The image's own corners at that threshold, found once per image (see OrbImageCache).
  const auto slot = static_cast<std::size_t>(level);
  if (cache.fast_threshold[slot] != lowest) {
    std::vector<cv::KeyPoint>& found = cache.fast_found[slot];
    cv::FAST(image(cv::Rect(min_x, min_y, max_x - min_x, max_y - min_y)), found, lowest, true);
    for (cv::KeyPoint& kp : found) {
      kp.pt.x += static_cast<float>(min_x);
      kp.pt.y += static_cast<float>(min_y);
    }
    cache.fast_threshold[slot] = lowest;
  }
  const float scale = static_cast<float>(pyramid_.scale(level));
  std::vector<std::vector<cv::KeyPoint>> per_cell(thresholds.size());
  for (const cv::KeyPoint& kp : cache.fast_found[slot]) {
    if (!allowed_by_mask(mask, kp.pt * scale)) {
      continue;
    }
    const int c =
        std::clamp((static_cast<int>(kp.pt.x) - min_x - kFastRing) / cell_width, 0, columns - 1);
    const int r =
        std::clamp((static_cast<int>(kp.pt.y) - min_y - kFastRing) / cell_height, 0, rows - 1);
    per_cell[static_cast<std::size_t>(r * columns + c)].push_back(kp);
  }

  std::vector<cv::KeyPoint> corners;
  corners.reserve(cache.fast_found[slot].size());
  for (std::size_t cell = 0; cell < per_cell.size(); ++cell) {
    const std::vector<cv::KeyPoint>& found = per_cell[cell];
    const auto initial = static_cast<float>(thresholds[cell].initial);
    const bool any_strong = std::any_of(
        found.begin(), found.end(), [&](const cv::KeyPoint& kp) { return kp.response >= initial; });
    const float needed = any_strong ? initial : static_cast<float>(thresholds[cell].fallback);
    std::copy_if(found.begin(), found.end(), std::back_inserter(corners),
                 [&](const cv::KeyPoint& kp) { return kp.response >= needed; });
  }
  const cv::Rect2f area(static_cast<float>(min_x + kFastRing),
                        static_cast<float>(min_y + kFastRing), static_cast<float>(width),
                        static_cast<float>(height));
  return distribute_quadtree(std::move(corners), area, pyramid_.feature_quota()[level]);
}

OrbExtractor::LevelFeatures OrbExtractor::extract_level(const cv::Mat& image, int level,
                                                        const cv::Mat& mask,
                                                        const FastThresholdPolicy& policy,
                                                        OrbImageCache& cache) const {
  LevelFeatures result;
  result.keypoints = detect_level(image, level, mask, policy, cache);
  if (result.keypoints.empty()) {
    return result;
  }
  // Orientation on the raw level image; the tests on a smoothed one, since single-pixel noise
  // would flip them (the ORB paper's 5x5-box / our 7x7 Gaussian, sigma 2, as ORB-SLAM).
  cv::Mat& blurred = cache.blurred[static_cast<std::size_t>(level)];
  if (blurred.empty()) {
    cv::GaussianBlur(image, blurred, cv::Size(7, 7), 2.0, 2.0, cv::BORDER_REFLECT_101);
  }
  result.descriptors.create(static_cast<int>(result.keypoints.size()), kOrbDescriptorBytes, CV_8U);
  const float scale = static_cast<float>(pyramid_.scale(level));
  for (std::size_t i = 0; i < result.keypoints.size(); ++i) {
    cv::KeyPoint& kp = result.keypoints[i];
    const cv::Point centre(cvRound(kp.pt.x), cvRound(kp.pt.y));
    kp.angle = centroid_.angle_degrees(image, centre);
    describe_orb(blurred, centre, kp.angle, pattern_,
                 {result.descriptors.ptr<std::uint8_t>(static_cast<int>(i)),
                  static_cast<std::size_t>(kOrbDescriptorBytes)});
    kp.octave = level;
    kp.size = static_cast<float>(kOrbPatchSize) * scale;
    kp.pt *= scale;
  }
  return result;
}

ImageBounds OrbExtractor::undistorted_bounds(cv::Size image_size) const {
  const auto width = static_cast<float>(image_size.width);
  const auto height = static_cast<float>(image_size.height);
  if (!camera_ || camera_->distortion().is_zero()) {
    return {0.0F, width, 0.0F, height};
  }
  const std::vector<cv::KeyPoint> corners = {
      {0.0F, 0.0F, 1.0F}, {width, 0.0F, 1.0F}, {0.0F, height, 1.0F}, {width, height, 1.0F}};
  const std::vector<cv::Point2f> moved = undistort(corners);
  return {std::min(moved[0].x, moved[2].x), std::max(moved[1].x, moved[3].x),
          std::min(moved[0].y, moved[1].y), std::max(moved[2].y, moved[3].y)};
}

std::vector<cv::Point2f> OrbExtractor::undistort(const std::vector<cv::KeyPoint>& keypoints) const {
  std::vector<cv::Point2f> points(keypoints.size());
  std::transform(keypoints.begin(), keypoints.end(), points.begin(),
                 [](const cv::KeyPoint& kp) { return kp.pt; });
  if (!camera_ || camera_->distortion().is_zero() || points.empty()) {
    return points;
  }
  const cv::Mat intrinsics = camera_->intrinsic_matrix();
  std::vector<cv::Point2f> undistorted;
  // P = K maps the normalised undistorted coordinates back to pixels.
  cv::undistortPoints(points, undistorted, intrinsics, camera_->distortion().as_cv(), cv::noArray(),
                      intrinsics);
  return undistorted;
}

}  // namespace stillslam
