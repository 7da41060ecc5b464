#include "stillslam/semantics/mask_growth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "stillslam/camera/depth_reading.hpp"

namespace stillslam {
namespace {

// The depths the mask covers, widened by the margin: the grown part stays in the layer.
std::pair<float, float> depth_band(const Detection& detection, const cv::Mat& depth,
                                   double margin) {
  float low = std::numeric_limits<float>::max();
  float high = 0.0F;
  const cv::Rect& roi = detection.mask_roi;
  for (int v = 0; v < roi.height; ++v) {
    const unsigned char* mask = detection.mask.ptr<unsigned char>(v);
    const float* row = depth.ptr<float>(roi.y + v);
    for (int u = 0; u < roi.width; ++u) {
      if (mask[u] != 0 && has_depth_reading(row[roi.x + u])) {
        low = std::min(low, row[roi.x + u]);
        high = std::max(high, row[roi.x + u]);
      }
    }
  }
  return {low - static_cast<float>(margin), high + static_cast<float>(margin)};
}

}  // namespace

void grow_mask_past_box(Detection& detection, const cv::Mat& depth,
                        const MaskGrowthSettings& settings, double step_relative,
                        double floor_rows_fraction) {
  const cv::Rect roi = detection.mask_roi;
  if (!detection.has_mask() || settings.max_share <= 0.0 || depth.type() != CV_32FC1 ||
      roi.empty() || detection.mask.size() != roi.size() ||
      (roi & cv::Rect(0, 0, depth.cols, depth.rows)) != roi) {
    return;
  }
  const int margin_x = static_cast<int>(std::lround(settings.max_share * roi.width));
  const int margin_y = static_cast<int>(std::lround(settings.max_share * roi.height));
  const cv::Rect outer = cv::Rect(roi.x - margin_x, roi.y - margin_y, roi.width + 2 * margin_x,
                                  roi.height + margin_y) &
                         cv::Rect(0, 0, depth.cols, depth.rows);
  if (outer == roi) {
    return;  // the box already reaches the image border on every side it may grow to
  }
  const auto [low, high] = depth_band(detection, depth, settings.band_margin_m);
  if (low > high) {
    return;
  }
  // A box cut by the image bottom shows no feet and no floor beside them.
  const bool cut_at_bottom = roi.y + roi.height == depth.rows;
  const int floor_row = cut_at_bottom
                            ? depth.rows
                            : roi.y + static_cast<int>(roi.height * (1.0 - floor_rows_fraction));
  cv::Mat grown(outer.size(), CV_8U, cv::Scalar(0));
  detection.mask.copyTo(grown(roi - outer.tl()));

  // Breadth-first from the mask's pixels on the box edge, outwards only.
  std::vector<cv::Point> frontier;
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      const bool on_edge =
          v == roi.y || u == roi.x || u == roi.x + roi.width - 1 || v == roi.y + roi.height - 1;
      if (on_edge && grown.at<unsigned char>(v - outer.y, u - outer.x) != 0 &&
          has_depth_reading(depth.at<float>(v, u))) {
        frontier.emplace_back(u, v);
      }
    }
  }
  bool any = false;
  for (std::size_t next = 0; next < frontier.size(); ++next) {
    const cv::Point p = frontier[next];
    const float z = depth.at<float>(p);
    for (const cv::Point d :
         {cv::Point(1, 0), cv::Point(-1, 0), cv::Point(0, 1), cv::Point(0, -1)}) {
      const cv::Point q = p + d;
      if (!outer.contains(q) || roi.contains(q) || q.y >= floor_row) {
        continue;
      }
      unsigned char& mark = grown.at<unsigned char>(q - outer.tl());
      const float zq = depth.at<float>(q);
      if (mark != 0 || !has_depth_reading(zq) || zq < low || zq > high ||
          !same_surface(z, zq, step_relative)) {
        continue;
      }
      mark = 255;
      any = true;
      frontier.push_back(q);
    }
  }
  if (!any) {
    return;
  }
  const cv::Rect extent = (cv::boundingRect(grown) + outer.tl()) | roi;
  detection.box |= cv::Rect2f(extent);
  detection.mask_roi = extent;
  detection.mask = grown(extent - outer.tl()).clone();
}

}  // namespace stillslam
