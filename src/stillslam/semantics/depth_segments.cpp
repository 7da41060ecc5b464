#include "stillslam/semantics/depth_segments.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace stillslam {
namespace {

// CV_8U, 255 where the reading is a surface.
cv::Mat valid_depth(const cv::Mat& depth, const DepthSegmentSettings& settings) {
  cv::Mat valid;
  cv::inRange(depth, settings.min_depth_m, settings.max_depth_m, valid);
  return valid;
}

// 255 on the nearer-first side of every depth jump between 4-neighbours.
void mark_jumps(const cv::Mat& depth, const cv::Mat& valid, double jump_relative, cv::Mat& edges) {
  for (int v = 0; v < depth.rows; ++v) {
    const auto* row = depth.ptr<float>(v);
    const auto* below = depth.ptr<float>(std::min(v + 1, depth.rows - 1));
    auto* edge = edges.ptr<std::uint8_t>(v);
    for (int u = 0; u < depth.cols; ++u) {
      const float here = row[u];
      const float right = row[std::min(u + 1, depth.cols - 1)];
      const float down = below[u];
      const auto jump = [&](float other) {
        return other > 0.0f && std::abs(here - other) > jump_relative * std::min(here, other);
      };
      if (valid.at<std::uint8_t>(v, u) == 0 || jump(right) || jump(down)) {
        edge[u] = 255;
      }
    }
  }
}

// 255 where g = ∇(1/d)·d changes by more than the threshold over `step` pixels.
void mark_creases(const cv::Mat& depth, const cv::Mat& valid, double threshold, int step,
                  cv::Mat& edges) {
  // Inverse depth smoothed over valid readings only (normalised convolution).
  cv::Mat weight;
  valid.convertTo(weight, CV_32F, 1.0 / 255.0);
  cv::Mat inverse = cv::Mat::zeros(depth.size(), CV_32F);
  cv::divide(1.0, depth, inverse);
  inverse = inverse.mul(weight);
  cv::Mat smooth_inverse;
  cv::Mat smooth_weight;
  cv::GaussianBlur(inverse, smooth_inverse, {5, 5}, 0.0);
  cv::GaussianBlur(weight, smooth_weight, {5, 5}, 0.0);
  cv::Mat w = smooth_inverse / cv::max(smooth_weight, 1e-6);

  const int rows = depth.rows;
  const int cols = depth.cols;
  cv::Mat gx(depth.size(), CV_32F, cv::Scalar(0));
  cv::Mat gy(depth.size(), CV_32F, cv::Scalar(0));
  // One-sided differences at the image border (clamped), so creases reach it: a crease that
  // stopped short of the border would leave the floor and the wall joined there.
  const auto clamped = [](int x, int size) { return std::clamp(x, 0, size - 1); };
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      const float centre = w.at<float>(v, u);
      if (centre <= 0.0f) {
        continue;
      }
      const int left = clamped(u - step, cols);
      const int right = clamped(u + step, cols);
      const int up = clamped(v - step, rows);
      const int down = clamped(v + step, rows);
      gx.at<float>(v, u) = (w.at<float>(v, right) - w.at<float>(v, left)) /
                           (static_cast<float>(right - left) * centre);
      gy.at<float>(v, u) =
          (w.at<float>(down, u) - w.at<float>(up, u)) / (static_cast<float>(down - up) * centre);
    }
  }
  const auto threshold_f = static_cast<float>(threshold);
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) {
      const auto differs = [&](int v2, int u2) {
        return std::hypot(gx.at<float>(v, u) - gx.at<float>(v2, u2),
                          gy.at<float>(v, u) - gy.at<float>(v2, u2)) > threshold_f;
      };
      const int right = clamped(u + step, cols);
      const int down = clamped(v + step, rows);
      if (differs(v, right) || differs(down, u)) {
        edges.at<std::uint8_t>((v + down) / 2, (u + right) / 2) = 255;
      }
    }
  }
}

// The edge bands belong to the surfaces beside them: each pass gives every unlabelled pixel
// with a reading the label of a 4-neighbour on the same surface (no depth jump between them),
// all pixels of a pass at once so no direction is favoured.
void grow_into_edges(cv::Mat& labels, const cv::Mat& depth, const cv::Mat& valid,
                     double jump_relative, int passes) {
  const std::array<cv::Point, 4> neighbours{{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
  for (int pass = 0; pass < passes; ++pass) {
    cv::Mat grown = labels.clone();
    bool changed = false;
    for (int v = 0; v < labels.rows; ++v) {
      for (int u = 0; u < labels.cols; ++u) {
        if (labels.at<int>(v, u) != 0 || valid.at<std::uint8_t>(v, u) == 0) {
          continue;
        }
        const float here = depth.at<float>(v, u);
        for (const cv::Point& step : neighbours) {
          const cv::Point other(u + step.x, v + step.y);
          if (other.x < 0 || other.y < 0 || other.x >= labels.cols || other.y >= labels.rows) {
            continue;
          }
          const int label = labels.at<int>(other);
          const float there = depth.at<float>(other);
          if (label != 0 && std::abs(here - there) <= jump_relative * std::min(here, there)) {
            grown.at<int>(v, u) = label;
            changed = true;
            break;
          }
        }
      }
    }
    labels = grown;
    if (!changed) {
      return;
    }
  }
}

}  // namespace

std::vector<Detection> propose_depth_segments(const cv::Mat& depth,
                                              const DepthSegmentSettings& settings) {
  std::vector<Detection> proposals;
  if (depth.empty() || depth.type() != CV_32F) {
    return proposals;
  }
  const int scale = std::max(1, settings.downscale);
  cv::Mat small;
  cv::resize(depth, small, {}, 1.0 / scale, 1.0 / scale, cv::INTER_NEAREST);
  const cv::Mat valid = valid_depth(small, settings);
  cv::Mat edges(small.size(), CV_8U, cv::Scalar(0));
  mark_jumps(small, valid, settings.jump_relative, edges);
  // The thresholds are per full-image pixel: g over a small-image pixel is `scale` times larger.
  const int step = std::max(1, settings.crease_step_px / scale);
  mark_creases(small, valid, settings.crease_relative_gradient * scale, step, edges);

  cv::Mat labels;
  cv::Mat stats;
  cv::Mat centroids;
  const int count =
      cv::connectedComponentsWithStats(255 - edges, labels, stats, centroids, 4, CV_32S);
  // Areas decide before the edge bands are shared out: a band is no evidence of size.
  std::vector<int> areas(static_cast<std::size_t>(count), 0);
  for (int label = 1; label < count; ++label) {
    areas[static_cast<std::size_t>(label)] = stats.at<int>(label, cv::CC_STAT_AREA);
  }
  // The smoothing reaches 2 pixels past a jump and the crease test `step` more.
  grow_into_edges(labels, small, valid, settings.jump_relative, 2 * step + 3);
  const double image_area = static_cast<double>(small.total());
  const cv::Size full_size = depth.size();
  for (int label = 1; label < count; ++label) {
    const double share = areas[static_cast<std::size_t>(label)] / image_area;
    if (share < settings.min_area_share || share > settings.max_area_share) {
      continue;
    }
    const cv::Mat whole = labels == label;
    const cv::Rect padded = cv::boundingRect(whole);
    if (padded.x == 0 && padded.br().x == small.cols) {
      continue;  // across the whole view: the floor, a wall or the ceiling, not an object
    }
    const cv::Mat piece = whole(padded);

    Detection detection;
    detection.class_name = kDepthSegmentClass;
    detection.score = 1.0f;
    detection.box = cv::Rect2f(
        static_cast<float>(padded.x * scale), static_cast<float>(padded.y * scale),
        static_cast<float>(padded.width * scale), static_cast<float>(padded.height * scale));
    detection.mask_roi = pixel_rect(detection.box, full_size);
    cv::resize(piece, detection.mask, detection.mask_roi.size(), 0.0, 0.0, cv::INTER_NEAREST);
    proposals.push_back(std::move(detection));
  }
  std::stable_sort(proposals.begin(), proposals.end(), [](const Detection& a, const Detection& b) {
    return mask_area(a) > mask_area(b);
  });
  return proposals;
}

}  // namespace stillslam
