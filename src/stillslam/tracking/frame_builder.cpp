#include "stillslam/tracking/frame_builder.hpp"

#include <cmath>

#include "stillslam/solve/line_triangulation.hpp"

namespace stillslam {

FrameBuilder::FrameBuilder(std::shared_ptr<const CameraRig> rig, const OrbExtractorSettings& orb,
                           DepthSamplingSettings depth, StereoMatcherSettings stereo,
                           const LineSettings& lines)
    : rig_(std::move(rig)), extractor_(orb, rig_->camera), depth_settings_(depth) {
  if (rig_->sensor == SensorKind::stereo) {
    stereo_.emplace(*rig_, extractor_, stereo);
  }
  if (lines.enabled) {
    line_extractor_.emplace(lines.extractor, rig_->camera);
  }
}

LineObservations FrameBuilder::extract_lines(const RgbdFrame& image,
                                             const cv::Mat& dynamic_mask) const {
  LineObservations lines;
  if (!line_extractor_) {
    return lines;
  }
  lines.features = line_extractor_->extract(image.grey, dynamic_mask);
  lines.from_depth.resize(lines.size());
  if (!rig_->has_depth() || image.depth.empty()) {
    return lines;
  }
  solve::LineFromDepthSettings fit;
  fit.min_depth = depth_settings_.min_depth;
  if (depth_settings_.max_depth > 0.0) {
    fit.max_depth = depth_settings_.max_depth;
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    // The undistorted segment is sampled on the depth grid as it is: depth is registered to
    // the distorted colour image, which differs by well under a pixel for the RGB-D sets here.
    if (const auto fitted =
            solve::line_from_depth(lines.features.segments[i], image.depth, rig_->camera, fit)) {
      lines.from_depth[i] = fitted->segment;
    }
  }
  return lines;
}

float FrameBuilder::sample_depth(const cv::Mat& depth, const cv::Point2f& pixel) const {
  const int u = static_cast<int>(std::lround(pixel.x));
  const int v = static_cast<int>(std::lround(pixel.y));
  if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) {
    return 0.0F;
  }
  const float z = depth.at<float>(v, u);
  if (!(z > depth_settings_.min_depth) ||
      (depth_settings_.max_depth > 0.0 && z > depth_settings_.max_depth)) {
    return 0.0F;
  }
  if (depth_settings_.edge_relative_jump > 0.0) {
    const int r = depth_settings_.edge_window_radius;
    const float limit = static_cast<float>(depth_settings_.edge_relative_jump) * z;
    for (int y = std::max(0, v - r); y <= std::min(depth.rows - 1, v + r); ++y) {
      const float* row = depth.ptr<float>(y);
      for (int x = std::max(0, u - r); x <= std::min(depth.cols - 1, u + r); ++x) {
        // A hole next to the keypoint is as suspicious as a jump: the sensor saw an edge there.
        if (row[x] <= 0.0F || std::abs(row[x] - z) > limit) {
          return 0.0F;
        }
      }
    }
  }
  return z;
}

Frame FrameBuilder::build(std::uint64_t id, const RgbdFrame& image, const cv::Mat& mask) const {
  return build(id, image, extract(image, mask));
}

OrbFeatures FrameBuilder::extract(const RgbdFrame& image, const cv::Mat& mask,
                                  OrbImageCache* cache) const {
  return extractor_.extract(image.grey, mask, cache);
}

Frame FrameBuilder::build(std::uint64_t id, const RgbdFrame& image, OrbFeatures features,
                          LineObservations lines) const {
  FeatureObservations observations;
  observations.features = std::move(features);
  observations.lines = std::move(lines);
  const std::size_t n = observations.features.size();
  observations.depth.assign(n, 0.0F);
  observations.u_right.assign(n, -1.0F);
  if (stereo_ && !image.right.empty()) {
    stereo_->fill(observations.features, image.grey, image.right, observations.depth,
                  observations.u_right);
  } else if (rig_->has_depth() && !image.depth.empty()) {
    const auto bf = static_cast<float>(rig_->bf);
    for (std::size_t i = 0; i < n; ++i) {
      // Depth is registered to the distorted colour image, so it is sampled at the raw pixel.
      const float z = sample_depth(image.depth, observations.features.keypoints[i].pt);
      if (z > 0.0F) {
        observations.depth[i] = z;
        observations.u_right[i] = observations.features.undistorted[i].x - bf / z;
      }
    }
  }
  return Frame(id, image.timestamp, rig_, std::move(observations));
}

}  // namespace stillslam
