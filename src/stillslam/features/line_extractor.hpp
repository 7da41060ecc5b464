#pragma once
// Line segments of the static background with LBD descriptors (YPL-SLAM, section 3.4): LSD
// (OpenCV contrib line_descriptor::LSDDetector, an octave pyramid) or ximgproc's
// FastLineDetector, cut by the dynamic mask, length- and count-limited, then described with
// features/lbd_descriptor (LBD, 256 bits) on the gradients of the octaves holding segments.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/line_descriptor.hpp>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/features/line_settings.hpp"

namespace stillslam {

// A segment's endpoints in level-0 pixels.
struct Segment2d {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d end = Eigen::Vector2d::Zero();

  [[nodiscard]] double length() const { return (end - start).norm(); }
  [[nodiscard]] Eigen::Vector2d midpoint() const { return 0.5 * (start + end); }
  // Homogeneous line through both endpoints, scaled so that (a, b) has unit norm: l . (u, v, 1)
  // is then the signed distance in pixels.
  [[nodiscard]] Eigen::Vector3d line() const;
};

struct LineFeatures {
  // As detected (distorted pixels); octave = LSD pyramid level; class_id = index.
  std::vector<cv::line_descriptor::KeyLine> keylines;
  // keylines[i]'s endpoints with the lens distortion removed (a copy without a camera).
  std::vector<Segment2d> segments;
  cv::Mat descriptors;  // N x 32 CV_8U (LBD), row i describes keylines[i]

  [[nodiscard]] std::size_t size() const { return keylines.size(); }
  [[nodiscard]] bool empty() const { return keylines.empty(); }
  [[nodiscard]] const std::uint8_t* descriptor(std::size_t i) const {
    return descriptors.ptr<std::uint8_t>(static_cast<int>(i));
  }
};

// The longest part of `segment` whose samples (one per pixel) stay off `dynamic_mask`
// (CV_8U, non-zero = moving); nullopt when every sample is masked. The mask is used as given
// (dilate it beforehand for a margin).
[[nodiscard]] std::optional<Segment2d> longest_unmasked_part(const Segment2d& segment,
                                                             const cv::Mat& dynamic_mask);

class LineExtractor {
 public:
  // Throws stillslam::Error for invalid settings (non-positive lengths or counts, LSD octaves
  // outside 1..2, scale < 2). With a camera whose distortion is non-zero, segments are the
  // undistorted endpoints.
  explicit LineExtractor(LineExtractorSettings settings = {},
                         std::optional<PinholeCamera> camera = std::nullopt);

  // `grey`: CV_8UC1. `dynamic_mask` (optional, CV_8UC1, same size): 255 on moving objects, the
  // mask that rejects points. Thread-safe: each call makes its own detector and descriptor.
  // The same as detect_segments, then describe.
  [[nodiscard]] LineFeatures extract(const cv::Mat& grey, const cv::Mat& dynamic_mask = {}) const;

  // The two steps of extract, apart for timing (bench/line_bench.cpp). detect_segments: the
  // detector's segments cut by the mask, limited, undistorted, with no descriptors yet;
  // describe: their LBD descriptors (the keylines must be detect_segments' on the same image).
  [[nodiscard]] LineFeatures detect_segments(const cv::Mat& grey,
                                             const cv::Mat& dynamic_mask = {}) const;
  void describe(const cv::Mat& grey, LineFeatures& features) const;

  [[nodiscard]] const LineExtractorSettings& settings() const { return settings_; }

 private:
  [[nodiscard]] std::vector<cv::line_descriptor::KeyLine> detect(const cv::Mat& grey) const;
  void undistort(LineFeatures& features) const;

  LineExtractorSettings settings_;
  std::optional<PinholeCamera> camera_;
};

}  // namespace stillslam
