#include "stillslam/dense/mask_spread.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "stillslam/semantics/mask_growth.hpp"

namespace stillslam {
namespace {

// A mask region's reference depth is this quantile of its readings, not the median: a box
// drawn around a person covers what is behind them too, often as much as the person, and the
// person is the near part.
constexpr double kReferenceQuantile = 0.3;

// The reference depth of each labelled region (index = label; 0 when it has no reading).
std::vector<float> region_reference_depths(const cv::Mat& labels, int regions,
                                           const cv::Mat& depth) {
  std::vector<std::vector<float>> readings(static_cast<std::size_t>(regions));
  for (int v = 0; v < labels.rows; ++v) {
    const auto* label = labels.ptr<int>(v);
    const auto* z = depth.ptr<float>(v);
    for (int u = 0; u < labels.cols; ++u) {
      if (label[u] > 0 && z[u] > 0.0F) {
        readings[static_cast<std::size_t>(label[u])].push_back(z[u]);
      }
    }
  }
  std::vector<float> references(readings.size(), 0.0F);
  for (std::size_t r = 0; r < readings.size(); ++r) {
    std::vector<float>& values = readings[r];
    if (!values.empty()) {
      const auto middle =
          values.begin() +
          static_cast<std::ptrdiff_t>(kReferenceQuantile * static_cast<double>(values.size() - 1));
      std::nth_element(values.begin(), middle, values.end());
      references[r] = *middle;
    }
  }
  return references;
}

struct Step {
  int u;
  int v;
  int steps;
  float reference;  // depth of the mask region growth started from
};

}  // namespace

cv::Mat spread_mask(const cv::Mat& mask, const cv::Mat& depth, const MaskSpreadSettings& settings) {
  if (!settings.enabled || settings.radius_px <= 0 || mask.empty() || cv::countNonZero(mask) == 0) {
    return mask;
  }
  cv::Mat labels;
  const int regions = cv::connectedComponents(mask != 0, labels, 8, CV_32S);
  const std::vector<float> references = region_reference_depths(labels, regions, depth);
  const auto band = static_cast<float>(settings.band);
  const auto within_band = [band](float z, float reference) {
    return z > 0.0F && std::abs(z - reference) <= band;
  };

  cv::Mat grown = mask != 0;
  std::deque<Step> frontier;
  for (int v = 0; v < labels.rows; ++v) {
    const auto* label = labels.ptr<int>(v);
    const auto* z = depth.ptr<float>(v);
    for (int u = 0; u < labels.cols; ++u) {
      const float reference = label[u] > 0 ? references[static_cast<std::size_t>(label[u])] : 0.0F;
      if (reference > 0.0F && within_band(z[u], reference)) {
        frontier.push_back({u, v, 0, reference});
      }
    }
  }
  constexpr int kNeighbours[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  while (!frontier.empty()) {
    const Step at = frontier.front();
    frontier.pop_front();
    if (at.steps >= settings.radius_px) {
      continue;
    }
    const float z = depth.at<float>(at.v, at.u);
    for (const auto& offset : kNeighbours) {
      const int u = at.u + offset[0];
      const int v = at.v + offset[1];
      if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows || grown.at<std::uint8_t>(v, u)) {
        continue;
      }
      const float next = depth.at<float>(v, u);
      if (within_band(next, at.reference) && same_surface(z, next, settings.step_relative)) {
        grown.at<std::uint8_t>(v, u) = 255;
        frontier.push_back({u, v, at.steps + 1, at.reference});
      }
    }
  }
  return grown;
}

}  // namespace stillslam
