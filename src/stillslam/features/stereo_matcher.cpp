#include "stillslam/features/stereo_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "stillslam/features/orb_matcher.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

// Right keypoint indices per image row: a keypoint at row y, octave o, may match any left
// keypoint within 2 x scale(o) rows (step 1 of the header).
std::vector<std::vector<int>> index_rows(const OrbFeatures& right, int rows) {
  std::vector<std::vector<int>> by_row(static_cast<std::size_t>(rows));
  for (std::size_t i = 0; i < right.size(); ++i) {
    const cv::KeyPoint& keypoint = right.keypoints[i];
    const double band = 2.0 * right.pyramid.scale(keypoint.octave);
    const int first = std::max(0, static_cast<int>(std::floor(keypoint.pt.y - band)));
    const int last = std::min(rows - 1, static_cast<int>(std::ceil(keypoint.pt.y + band)));
    for (int row = first; row <= last; ++row) {
      by_row[static_cast<std::size_t>(row)].push_back(static_cast<int>(i));
    }
  }
  return by_row;
}

// SAD between two (2w+1)^2 windows, each taken relative to its centre pixel (ORB-SLAM2 subtracts
// the centre so that a brightness offset between the cameras does not count).
float centred_sad(const cv::Mat& left, cv::Point left_centre, const cv::Mat& right,
                  cv::Point right_centre, int w) {
  const int left_offset = left.at<std::uint8_t>(left_centre);
  const int right_offset = right.at<std::uint8_t>(right_centre);
  int sum = 0;
  for (int dy = -w; dy <= w; ++dy) {
    const std::uint8_t* l = left.ptr<std::uint8_t>(left_centre.y + dy) + left_centre.x;
    const std::uint8_t* r = right.ptr<std::uint8_t>(right_centre.y + dy) + right_centre.x;
    for (int dx = -w; dx <= w; ++dx) {
      sum += std::abs((l[dx] - left_offset) - (r[dx] - right_offset));
    }
  }
  return static_cast<float>(sum);
}

}  // namespace

StereoMatcher::StereoMatcher(StereoMatcherSettings settings, double bf, double fx)
    : settings_(settings), bf_(bf) {
  if (!(bf > 0.0) || !(fx > 0.0) || !std::isfinite(bf)) {
    throw Error("stereo matcher: bf and fx must be positive");
  }
  if (settings_.window_radius < 1 || settings_.search_radius < 1) {
    throw Error("stereo matcher: the SAD window and search radius must be at least 1 pixel");
  }
  const double baseline = bf / fx;
  const double min_depth = settings_.min_depth > 0.0 ? settings_.min_depth : baseline;
  max_disparity_ = bf / min_depth;
  min_disparity_ = settings_.max_depth > 0.0 ? bf / settings_.max_depth : 0.0;
}

StereoMatches StereoMatcher::match(const OrbFeatures& left, const std::vector<cv::Mat>& left_levels,
                                   const OrbFeatures& right,
                                   const std::vector<cv::Mat>& right_levels) const {
  StereoMatches result;
  result.depth.assign(left.size(), 0.0F);
  result.u_right.assign(left.size(), -1.0F);
  if (left.empty() || right.empty() || left_levels.empty()) {
    return result;
  }
  const int rows = left_levels.front().rows;
  const auto by_row = index_rows(right, rows);
  const int w = settings_.window_radius;
  const int search = settings_.search_radius;
  std::vector<float> sads(static_cast<std::size_t>(2 * search + 1));
  std::vector<std::pair<float, std::size_t>> accepted;  // (SAD, left keypoint)

  for (std::size_t i = 0; i < left.size(); ++i) {
    const cv::KeyPoint& keypoint = left.keypoints[i];
    const int row = static_cast<int>(std::lround(keypoint.pt.y));
    if (row < 0 || row >= rows) {
      continue;
    }
    const double min_u = keypoint.pt.x - max_disparity_;
    const double max_u = keypoint.pt.x - min_disparity_;
    if (max_u < 0.0) {
      continue;
    }
    // Step 2: the closest descriptor among right keypoints of the octave or its neighbours.
    int best_distance = settings_.max_descriptor_distance;
    int best = -1;
    for (const int candidate : by_row[static_cast<std::size_t>(row)]) {
      const cv::KeyPoint& other = right.keypoints[static_cast<std::size_t>(candidate)];
      if (std::abs(other.octave - keypoint.octave) > 1 || other.pt.x < min_u ||
          other.pt.x > max_u) {
        continue;
      }
      const int distance = hamming_distance(left.descriptor(i),
                                            right.descriptor(static_cast<std::size_t>(candidate)));
      if (distance < best_distance) {
        best_distance = distance;
        best = candidate;
      }
    }
    if (best < 0) {
      continue;
    }
    // Step 3: SAD along the row on the keypoint's level, then the parabola's vertex.
    const int level = keypoint.octave;
    const cv::Mat& left_image = left_levels.at(static_cast<std::size_t>(level));
    const cv::Mat& right_image = right_levels.at(static_cast<std::size_t>(level));
    const double inverse_scale = left.pyramid.inverse_scale(level);
    const cv::Point centre(static_cast<int>(std::lround(keypoint.pt.x * inverse_scale)),
                           static_cast<int>(std::lround(keypoint.pt.y * inverse_scale)));
    const int right_u0 = static_cast<int>(
        std::lround(right.keypoints[static_cast<std::size_t>(best)].pt.x * inverse_scale));
    if (centre.x - w < 0 || centre.x + w >= left_image.cols || centre.y - w < 0 ||
        centre.y + w >= left_image.rows || centre.y + w >= right_image.rows ||
        right_u0 - search - w < 0 || right_u0 + search + w >= right_image.cols) {
      continue;
    }
    float best_sad = std::numeric_limits<float>::max();
    int best_offset = 0;
    for (int offset = -search; offset <= search; ++offset) {
      const float sad =
          centred_sad(left_image, centre, right_image, {right_u0 + offset, centre.y}, w);
      sads[static_cast<std::size_t>(offset + search)] = sad;
      if (sad < best_sad) {
        best_sad = sad;
        best_offset = offset;
      }
    }
    if (best_offset == -search || best_offset == search) {
      continue;  // the minimum is at the edge of the search: no vertex to fit
    }
    const float before = sads[static_cast<std::size_t>(best_offset + search - 1)];
    const float at = sads[static_cast<std::size_t>(best_offset + search)];
    const float after = sads[static_cast<std::size_t>(best_offset + search + 1)];
    const float curvature = before + after - 2.0F * at;
    if (!(curvature > 0.0F)) {
      continue;
    }
    const float delta = (before - after) / (2.0F * curvature);
    if (delta < -1.0F || delta > 1.0F) {
      continue;
    }
    const auto scale = static_cast<float>(left.pyramid.scale(level));
    float u_right = scale * (static_cast<float>(right_u0 + best_offset) + delta);
    float disparity = keypoint.pt.x - u_right;
    if (disparity < min_disparity_ || disparity >= max_disparity_) {
      continue;
    }
    if (disparity <= 0.0F) {  // only when max_depth = 0: a point at infinity, kept far away
      disparity = 0.01F;
      u_right = keypoint.pt.x - disparity;
    }
    result.depth[i] = static_cast<float>(bf_ / disparity);
    result.u_right[i] = u_right;
    accepted.emplace_back(best_sad, i);
  }

  // Step 4: outliers by the median SAD.
  if (!accepted.empty()) {
    std::sort(accepted.begin(), accepted.end());
    const float median = accepted[accepted.size() / 2].first;
    const auto limit = static_cast<float>(settings_.outlier_sad_factor) * median;
    for (const auto& [sad, index] : accepted) {
      if (sad > limit) {
        result.depth[index] = 0.0F;
        result.u_right[index] = -1.0F;
      } else {
        ++result.matched;
      }
    }
  }
  return result;
}

}  // namespace stillslam
