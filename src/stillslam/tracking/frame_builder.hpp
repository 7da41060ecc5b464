#pragma once
// First step of tracking: an RGB-D image pair or a rectified stereo pair becomes a Frame — ORB
// features (undistorted), the depth at each keypoint and its (virtual) right coordinate: sampled
// from the depth image (ORB-SLAM2's RGB-D model) or matched in the right image (stereo); and,
// with Lines.enabled, line segments outside the dynamic mask with the 3-D segment that the depth
// along each supports.
#include <cstdint>
#include <memory>
#include <optional>

#include "stillslam/features/line_extractor.hpp"
#include "stillslam/features/line_settings.hpp"
#include "stillslam/features/orb_extractor.hpp"
#include "stillslam/io/rgbd_dataset.hpp"
#include "stillslam/map/frame.hpp"
#include "stillslam/tracking/stereo_observations.hpp"

namespace stillslam {

struct DepthSamplingSettings {
  double min_depth = 0.1;  // metres; nearer readings are sensor artefacts
  double max_depth = 0.0;  // metres; 0 = no limit beyond the sensor's own
  // Depth sampled right at an object boundary is unreliable when depth and colour are not
  // perfectly registered (7-Scenes) or simply noisy (every Kinect): a keypoint whose
  // neighbourhood spans a depth jump larger than this fraction of its depth keeps its pixel but
  // loses its depth (it is then used like a monocular keypoint). 0 disables the check.
  double edge_relative_jump = 0.05;
  int edge_window_radius = 2;  // pixels: the neighbourhood is (2r+1) x (2r+1)
};

class FrameBuilder {
 public:
  // `stereo` is used by a stereo rig only.
  FrameBuilder(std::shared_ptr<const CameraRig> rig, const OrbExtractorSettings& orb,
               DepthSamplingSettings depth = {}, StereoMatcherSettings stereo = {},
               const LineSettings& lines = {});
  FrameBuilder(const FrameBuilder&) = delete;  // stereo_ refers to extractor_
  FrameBuilder& operator=(const FrameBuilder&) = delete;

  // `mask` (optional CV_8UC1): 0 where no keypoint may be detected.
  [[nodiscard]] Frame build(std::uint64_t id, const RgbdFrame& image,
                            const cv::Mat& mask = {}) const;
  // The two halves of build(), for a caller that filters the features in between (dynamic
  // feature rejection): extraction, then depth sampling and the frame.
  // `cache`: see OrbImageCache (a second extraction of the same image reuses the first's work).
  [[nodiscard]] OrbFeatures extract(const RgbdFrame& image, const cv::Mat& mask = {},
                                    OrbImageCache* cache = nullptr) const;
  [[nodiscard]] Frame build(std::uint64_t id, const RgbdFrame& image, OrbFeatures features,
                            LineObservations lines = {}) const;
  // Line segments off `dynamic_mask` (CV_8U, 255 = moving; may be empty) with their 3-D
  // segments from depth; empty when lines are off.
  [[nodiscard]] LineObservations extract_lines(const RgbdFrame& image,
                                               const cv::Mat& dynamic_mask) const;
  [[nodiscard]] bool extracts_lines() const { return line_extractor_.has_value(); }
  [[nodiscard]] const CameraRig& rig() const { return *rig_; }
  [[nodiscard]] const OrbExtractor& extractor() const { return extractor_; }

  // Depth at a distorted keypoint position, or 0 when unusable (see DepthSamplingSettings).
  [[nodiscard]] float sample_depth(const cv::Mat& depth, const cv::Point2f& pixel) const;

 private:
  std::shared_ptr<const CameraRig> rig_;
  OrbExtractor extractor_;
  DepthSamplingSettings depth_settings_;
  std::optional<StereoObservations> stereo_;  // for a stereo rig
  std::optional<LineExtractor> line_extractor_;
};

}  // namespace stillslam
