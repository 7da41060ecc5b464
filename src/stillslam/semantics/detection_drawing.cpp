#include "stillslam/semantics/detection_drawing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>

namespace stillslam {
namespace {

// Well-separated hues by golden-ratio stepping, so neighbouring class ids differ visibly.
cv::Scalar class_colour(int class_id) {
  const double hue = std::fmod(0.618033988749895 * (class_id + 1), 1.0) * 180.0;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 220, 255));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const auto pixel = bgr.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(pixel[0]), static_cast<double>(pixel[1]),
          static_cast<double>(pixel[2])};
}

}  // namespace

cv::Mat draw_detections(const cv::Mat& bgr, const std::vector<Detection>& detections) {
  cv::Mat canvas = bgr.clone();
  const cv::Rect image_rect(cv::Point(), canvas.size());
  for (const Detection& detection : detections) {
    if (!detection.has_mask()) {
      continue;
    }
    const cv::Rect roi = detection.mask_roi & image_rect;
    if (roi.empty() || roi.size() != detection.mask_roi.size()) {
      continue;
    }
    cv::Mat region = canvas(roi);
    cv::Mat tinted;
    cv::addWeighted(region, 0.5,
                    cv::Mat(region.size(), region.type(), class_colour(detection.class_id)), 0.5,
                    0.0, tinted);
    tinted.copyTo(region, detection.mask);
  }
  const int thickness = std::max(1, static_cast<int>(std::lround(canvas.cols / 400.0)));
  const double font_scale = std::max(0.4, canvas.cols / 1600.0);
  for (const Detection& detection : detections) {
    const cv::Scalar colour = class_colour(detection.class_id);
    const cv::Rect box = pixel_rect(detection.box, canvas.size());
    cv::rectangle(canvas, box, colour, thickness);
    std::array<char, 16> score{};
    std::snprintf(score.data(), score.size(), " %.2f", static_cast<double>(detection.score));
    const std::string label = detection.class_name + score.data();
    int baseline = 0;
    const cv::Size text =
        cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, font_scale, thickness, &baseline);
    const int top = std::max(0, box.y - text.height - baseline - 2);
    cv::rectangle(canvas, cv::Rect(box.x, top, text.width + 2, text.height + baseline + 2), colour,
                  cv::FILLED);
    cv::putText(canvas, label, cv::Point(box.x + 1, top + text.height + 1),
                cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(0, 0, 0), thickness, cv::LINE_AA);
  }
  return canvas;
}

}  // namespace stillslam
