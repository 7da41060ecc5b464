#include "stillslam/viewer/frame_picture.hpp"

#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/report/keypoint_overlay.hpp"

namespace stillslam {

cv::Mat frame_picture(const cv::Mat& colour, const std::optional<KeypointRejection>& rejection,
                      int max_width) {
  cv::Mat picture;
  if (rejection) {
    cv::Mat objects = colour.clone();
    draw_dynamic_objects(objects, *rejection);
    picture = draw_keypoint_rejection(objects, *rejection);
  } else {
    picture = colour;
  }
  if (picture.cols > max_width) {
    const double scale = static_cast<double>(max_width) / picture.cols;
    cv::Mat smaller;
    cv::resize(picture, smaller, cv::Size(), scale, scale, cv::INTER_AREA);
    picture = smaller;
  }
  return picture;
}

std::string jpeg_bytes(const cv::Mat& picture, int quality) {
  std::vector<unsigned char> bytes;
  cv::imencode(".jpg", picture, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
  return {bytes.begin(), bytes.end()};
}

}  // namespace stillslam
