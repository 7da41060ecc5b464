#include "stillslam/features/line_extractor.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/fast_line_detector.hpp>

#include "stillslam/features/lbd_descriptor.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

using cv::line_descriptor::KeyLine;

void require(bool condition, const std::string& problem) {
  if (!condition) {
    throw Error("line extractor settings: " + problem);
  }
}

float octave_scale(const LineExtractorSettings& settings, int octave) {
  return std::pow(static_cast<float>(settings.lsd_scale), static_cast<float>(octave));
}

Segment2d segment_of(const KeyLine& keyline) {
  return {Eigen::Vector2d(keyline.startPointX, keyline.startPointY),
          Eigen::Vector2d(keyline.endPointX, keyline.endPointY)};
}

// Rewrites the keyline's endpoints (level-0 pixels) and every field derived from them, with the
// conventions of LSDDetector (lengths and pixel counts measured in the keyline's octave image,
// response relative to that image's larger side); describe reads the octave endpoints.
void set_endpoints(KeyLine& keyline, const Segment2d& segment, float scale, cv::Size octave_size) {
  keyline.startPointX = static_cast<float>(segment.start.x());
  keyline.startPointY = static_cast<float>(segment.start.y());
  keyline.endPointX = static_cast<float>(segment.end.x());
  keyline.endPointY = static_cast<float>(segment.end.y());
  keyline.sPointInOctaveX = keyline.startPointX / scale;
  keyline.sPointInOctaveY = keyline.startPointY / scale;
  keyline.ePointInOctaveX = keyline.endPointX / scale;
  keyline.ePointInOctaveY = keyline.endPointY / scale;
  const float dx = keyline.ePointInOctaveX - keyline.sPointInOctaveX;
  const float dy = keyline.ePointInOctaveY - keyline.sPointInOctaveY;
  keyline.lineLength = std::sqrt(dx * dx + dy * dy);
  keyline.numOfPixels = static_cast<int>(std::max(std::abs(dx), std::abs(dy))) + 1;
  keyline.angle =
      std::atan2(keyline.endPointY - keyline.startPointY, keyline.endPointX - keyline.startPointX);
  keyline.size =
      (keyline.endPointX - keyline.startPointX) * (keyline.endPointY - keyline.startPointY);
  keyline.response =
      keyline.lineLength / static_cast<float>(std::max(octave_size.width, octave_size.height));
  keyline.pt = cv::Point2f(0.5F * (keyline.startPointX + keyline.endPointX),
                           0.5F * (keyline.startPointY + keyline.endPointY));
}

cv::Size octave_size(cv::Size image, float scale) {
  return {static_cast<int>(static_cast<float>(image.width) / scale),
          static_cast<int>(static_cast<float>(image.height) / scale)};
}

// The next octave of LSD's pyramid: smoothed against aliasing, then reduced by lsd_scale.
cv::Mat next_octave(const cv::Mat& image, const LineExtractorSettings& settings) {
  cv::Mat smoothed;
  cv::GaussianBlur(image, smoothed, cv::Size(5, 5), 1.0);
  cv::Mat reduced;
  cv::resize(smoothed, reduced, octave_size(image.size(), static_cast<float>(settings.lsd_scale)),
             0.0, 0.0, cv::INTER_LINEAR);
  return reduced;
}

std::vector<KeyLine> fast_line_segments(const cv::Mat& grey,
                                        const LineExtractorSettings& settings) {
  const cv::Ptr<cv::ximgproc::FastLineDetector> detector = cv::ximgproc::createFastLineDetector(
      static_cast<int>(std::floor(settings.min_length)),
      static_cast<float>(settings.fld_distance_threshold), settings.fld_canny_low,
      settings.fld_canny_high, settings.fld_canny_aperture, settings.fld_merge);
  std::vector<cv::Vec4f> raw;
  detector->detect(grey, raw);
  std::vector<KeyLine> keylines;
  keylines.reserve(raw.size());
  for (const cv::Vec4f& line : raw) {
    KeyLine keyline;
    keyline.octave = 0;
    set_endpoints(keyline, {Eigen::Vector2d(line[0], line[1]), Eigen::Vector2d(line[2], line[3])},
                  1.0F, grey.size());
    keylines.push_back(keyline);
  }
  return keylines;
}

// Samples every pixel along the segment: true where the mask is set.
std::vector<bool> masked_samples(const Segment2d& segment, const cv::Mat& mask) {
  const int count = std::max(2, static_cast<int>(std::ceil(segment.length())) + 1);
  std::vector<bool> masked(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(count - 1);
    const Eigen::Vector2d p = segment.start + t * (segment.end - segment.start);
    const int x = std::clamp(static_cast<int>(std::lround(p.x())), 0, mask.cols - 1);
    const int y = std::clamp(static_cast<int>(std::lround(p.y())), 0, mask.rows - 1);
    masked[static_cast<std::size_t>(k)] = mask.at<std::uint8_t>(y, x) != 0;
  }
  return masked;
}

}  // namespace

Eigen::Vector3d Segment2d::line() const {
  const Eigen::Vector3d l =
      Eigen::Vector3d(start.x(), start.y(), 1.0).cross(Eigen::Vector3d(end.x(), end.y(), 1.0));
  return l / l.head<2>().norm();
}

std::optional<Segment2d> longest_unmasked_part(const Segment2d& segment,
                                               const cv::Mat& dynamic_mask) {
  const std::vector<bool> masked = masked_samples(segment, dynamic_mask);
  std::size_t best_begin = 0;
  std::size_t best_length = 0;
  std::size_t run_begin = 0;
  for (std::size_t k = 0; k <= masked.size(); ++k) {
    if (k == masked.size() || masked[k]) {
      if (k - run_begin > best_length) {
        best_begin = run_begin;
        best_length = k - run_begin;
      }
      run_begin = k + 1;
    }
  }
  if (best_length < 2) {
    return std::nullopt;
  }
  const double last = static_cast<double>(masked.size() - 1);
  const Eigen::Vector2d direction = segment.end - segment.start;
  return Segment2d{
      segment.start + (static_cast<double>(best_begin) / last) * direction,
      segment.start + (static_cast<double>(best_begin + best_length - 1) / last) * direction};
}

LineExtractor::LineExtractor(LineExtractorSettings settings, std::optional<PinholeCamera> camera)
    : settings_(settings), camera_(std::move(camera)) {
  require(settings_.min_length > 0.0, "min_length must be positive");
  require(settings_.max_lines > 0, "max_lines must be positive");
  require(settings_.lsd_octaves >= 1 && settings_.lsd_octaves <= 2,
          "lsd_octaves must be 1 or 2 (a third octave is not measured)");
  require(settings_.lsd_scale >= 2, "lsd_scale must be at least 2");
  require(settings_.mask_margin >= 0, "mask_margin must not be negative");
}

std::vector<KeyLine> LineExtractor::detect(const cv::Mat& grey) const {
  if (settings_.detector == LineDetectorKind::fld) {
    return fast_line_segments(grey, settings_);
  }
  const cv::Ptr<cv::line_descriptor::LSDDetector> lsd =
      cv::line_descriptor::LSDDetector::createLSDDetector();
  std::vector<KeyLine> keylines;
  lsd->detect(grey, keylines, settings_.lsd_scale, settings_.lsd_octaves);
  return keylines;
}

LineFeatures LineExtractor::extract(const cv::Mat& grey, const cv::Mat& dynamic_mask) const {
  LineFeatures features = detect_segments(grey, dynamic_mask);
  describe(grey, features);
  return features;
}

LineFeatures LineExtractor::detect_segments(const cv::Mat& grey,
                                            const cv::Mat& dynamic_mask) const {
  if (grey.empty() || grey.type() != CV_8UC1) {
    throw Error("line extractor: the image must be a non-empty CV_8UC1");
  }
  if (!dynamic_mask.empty() &&
      (dynamic_mask.size() != grey.size() || dynamic_mask.type() != CV_8UC1)) {
    throw Error("line extractor: the dynamic mask must be CV_8UC1 of the image's size");
  }
  cv::Mat mask = dynamic_mask;
  if (!mask.empty() && settings_.mask_margin > 0) {
    const int side = 2 * settings_.mask_margin + 1;
    cv::dilate(dynamic_mask, mask, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side)));
  }

  std::vector<KeyLine> kept;
  for (KeyLine& keyline : detect(grey)) {
    Segment2d segment = segment_of(keyline);
    if (!mask.empty()) {
      const std::optional<Segment2d> part = longest_unmasked_part(segment, mask);
      if (!part) {
        continue;
      }
      segment = *part;
    }
    if (segment.length() < settings_.min_length) {
      continue;
    }
    const float scale = octave_scale(settings_, keyline.octave);
    set_endpoints(keyline, segment, scale, octave_size(grey.size(), scale));
    kept.push_back(keyline);
  }
  // The longest first (in level-0 pixels); ties keep the detector's order.
  std::stable_sort(kept.begin(), kept.end(), [this](const KeyLine& a, const KeyLine& b) {
    return a.lineLength * octave_scale(settings_, a.octave) >
           b.lineLength * octave_scale(settings_, b.octave);
  });
  if (kept.size() > static_cast<std::size_t>(settings_.max_lines)) {
    kept.resize(static_cast<std::size_t>(settings_.max_lines));
  }
  // class_id is the keyline's index in the features.
  for (std::size_t i = 0; i < kept.size(); ++i) {
    kept[i].class_id = static_cast<int>(i);
  }

  LineFeatures features;
  features.keylines = std::move(kept);
  features.descriptors = cv::Mat(0, 32, CV_8UC1);
  undistort(features);
  return features;
}

void LineExtractor::describe(const cv::Mat& grey, LineFeatures& features) const {
  features.descriptors = cv::Mat(static_cast<int>(features.size()), kLbdBytes, CV_8UC1);
  // Gradients only of the octaves that hold segments (FLD: level 0 alone), made once and shared
  // by their segments; each segment is described in its own octave's pixels.
  int top_octave = -1;
  for (const KeyLine& keyline : features.keylines) {
    top_octave = std::max(top_octave, keyline.octave);
  }
  const LbdDescriptor lbd;  // the paper's m = 9, w = 7
  cv::Mat octave_image = grey;
  for (int octave = 0; octave <= top_octave; ++octave) {
    if (octave > 0) {
      octave_image = next_octave(octave_image, settings_);
    }
    const auto on_octave = [octave](const KeyLine& keyline) { return keyline.octave == octave; };
    if (std::none_of(features.keylines.begin(), features.keylines.end(), on_octave)) {
      continue;
    }
    const ImageGradients gradients = ImageGradients::of(octave_image);
    for (std::size_t i = 0; i < features.size(); ++i) {
      const KeyLine& keyline = features.keylines[i];
      if (on_octave(keyline)) {
        lbd.describe(gradients, Eigen::Vector2f(keyline.sPointInOctaveX, keyline.sPointInOctaveY),
                     Eigen::Vector2f(keyline.ePointInOctaveX, keyline.ePointInOctaveY),
                     features.descriptors.ptr<std::uint8_t>(static_cast<int>(i)));
      }
    }
  }
}

void LineExtractor::undistort(LineFeatures& features) const {
  features.segments.clear();
  features.segments.reserve(features.size());
  for (const KeyLine& keyline : features.keylines) {
    features.segments.push_back(segment_of(keyline));
  }
  if (!camera_ || camera_->distortion().is_zero() || features.empty()) {
    return;
  }
  std::vector<cv::Point2f> points;
  points.reserve(2 * features.size());
  for (const Segment2d& segment : features.segments) {
    points.emplace_back(static_cast<float>(segment.start.x()),
                        static_cast<float>(segment.start.y()));
    points.emplace_back(static_cast<float>(segment.end.x()), static_cast<float>(segment.end.y()));
  }
  const cv::Mat intrinsics = camera_->intrinsic_matrix();
  std::vector<cv::Point2f> undistorted;
  cv::undistortPoints(points, undistorted, intrinsics, camera_->distortion().as_cv(), cv::noArray(),
                      intrinsics);
  for (std::size_t i = 0; i < features.segments.size(); ++i) {
    features.segments[i].start = Eigen::Vector2d(undistorted[2 * i].x, undistorted[2 * i].y);
    features.segments[i].end = Eigen::Vector2d(undistorted[2 * i + 1].x, undistorted[2 * i + 1].y);
  }
}

}  // namespace stillslam
