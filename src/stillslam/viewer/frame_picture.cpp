#include "stillslam/viewer/frame_picture.hpp"

#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/report/keypoint_overlay.hpp"

namespace stillslam {

std::string frame_picture_jpeg(const cv::Mat& colour,
                               const std::optional<KeypointRejection>& rejection,
                               const ViewerSettings& settings) {
  cv::Mat picture;
  if (rejection) {
    cv::Mat objects = colour.clone();
    draw_dynamic_objects(objects, *rejection);
    picture = draw_keypoint_rejection(objects, *rejection);
  } else {
    picture = colour;
  }
  if (picture.cols > settings.image_width) {
    const double scale = static_cast<double>(settings.image_width) / picture.cols;
    cv::Mat smaller;
    cv::resize(picture, smaller, cv::Size(), scale, scale, cv::INTER_AREA);
    picture = smaller;
  }
  std::vector<unsigned char> bytes;
  cv::imencode(".jpg", picture, bytes, {cv::IMWRITE_JPEG_QUALITY, settings.jpeg_quality});
  return {bytes.begin(), bytes.end()};
}

}  // namespace stillslam
