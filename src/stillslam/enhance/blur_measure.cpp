#include "stillslam/enhance/blur_measure.hpp"

#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace stillslam {
namespace {

// One direction of the blur effect on 8-bit grey values. Everything stays 8-bit (SIMD-fast):
// the re-blurred image is rounded to integers, far finer than the differences that matter, and
// the saturating subtraction of 8-bit images is the paper's max(0, D_F - D_B) itself.
double blur_along(const cv::Mat& grey, int low_pass_length, bool along_rows) {
  cv::Mat smoothed;
  const cv::Size box = along_rows ? cv::Size(low_pass_length, 1) : cv::Size(1, low_pass_length);
  cv::blur(grey, smoothed, box, cv::Point(-1, -1), cv::BORDER_REFLECT);
  // Differences between neighbours along the direction, of the image and of its re-blurred copy.
  const cv::Rect later = along_rows ? cv::Rect(1, 0, grey.cols - 1, grey.rows)
                                    : cv::Rect(0, 1, grey.cols, grey.rows - 1);
  const cv::Rect earlier = along_rows ? cv::Rect(0, 0, grey.cols - 1, grey.rows)
                                      : cv::Rect(0, 0, grey.cols, grey.rows - 1);
  cv::Mat image_variation;
  cv::Mat smoothed_variation;
  cv::absdiff(grey(later), grey(earlier), image_variation);
  cv::absdiff(smoothed(later), smoothed(earlier), smoothed_variation);
  // The variation the low-pass filter took away (saturating at 0): large in a sharp image.
  cv::Mat lost;
  cv::subtract(image_variation, smoothed_variation, lost);
  const double total = cv::sum(image_variation)[0];
  if (total <= 0.0) {
    return 1.0;  // a flat image: nothing to see, as blurred as an image can be
  }
  return (total - cv::sum(lost)[0]) / total;
}

}  // namespace

BlurMeasure measure_blur(const cv::Mat& image, const BlurMeasureSettings& settings) {
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw std::invalid_argument("measure_blur: the image must be 8-bit grey or BGR");
  }
  if (image.cols <= settings.low_pass_length || image.rows <= settings.low_pass_length) {
    throw std::invalid_argument("measure_blur: the image is smaller than the low-pass filter");
  }
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = image;
  }
  return {blur_along(grey, settings.low_pass_length, true),
          blur_along(grey, settings.low_pass_length, false)};
}

}  // namespace stillslam
