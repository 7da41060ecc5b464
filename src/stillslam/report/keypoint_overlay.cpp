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

void draw_dynamic_objects(cv::Mat& picture, const KeypointRejection& rejection) {
  if (!rejection.dynamic_mask.empty() && rejection.dynamic_mask.size() == picture.size()) {
    cv::Mat tinted = picture.clone();
    tinted.setTo(cv::Scalar(40, 40, 230), rejection.dynamic_mask);
    cv::addWeighted(picture, 0.65, tinted, 0.35, 0.0, picture);
  }
  for (const cv::Rect2f& box : rejection.boxes) {
    cv::rectangle(picture, box, cv::Scalar(0, 215, 255), 2);
  }
}

}  // namespace stillslam
