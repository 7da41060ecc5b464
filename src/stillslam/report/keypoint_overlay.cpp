#include "stillslam/report/keypoint_overlay.hpp"

#include <vector>

#include <opencv2/imgproc.hpp>

namespace stillslam {

cv::Mat draw_keypoint_rejection(const cv::Mat& colour, const KeypointRejection& rejection,
                                const cv::Mat& ground_truth_mask) {
  cv::Mat picture = colour.clone();
  if (!ground_truth_mask.empty()) {
    std::vector<std::vector<cv::Point>> outlines;
    cv::findContours(ground_truth_mask > 0, outlines, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(picture, outlines, -1, cv::Scalar(255, 255, 0), 2);
  }
  for (const cv::Point2f& p : rejection.kept) {
    cv::circle(picture, p, 2, cv::Scalar(0, 200, 0), cv::FILLED);
  }
  for (const cv::Point2f& p : rejection.rejected) {
    cv::circle(picture, p, 2, cv::Scalar(0, 0, 255), cv::FILLED);
  }
  return picture;
}

}  // namespace stillslam
