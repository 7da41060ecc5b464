#include "stillslam/dense/keyframe_images.hpp"

#include <cmath>

#include <spdlog/spdlog.h>

#include "stillslam/util/error.hpp"

namespace stillslam {

KeyframeImages::KeyframeImages(const FrameSequence& frames, const CameraRig& rig)
    : frames_(frames) {
  if (rig.depth_camera) {
    registration_.emplace(*rig.depth_camera, rig.camera);
  }
  for (std::size_t i = 0; i < frames.size(); ++i) {
    index_by_time_.emplace(frames.timestamp(i), i);
  }
}

std::optional<RgbdFrame> KeyframeImages::load(double timestamp) const {
  constexpr double kSameTime = 1e-6;
  auto next = index_by_time_.lower_bound(timestamp - kSameTime);
  if (next == index_by_time_.end() || std::abs(next->first - timestamp) > kSameTime) {
    spdlog::warn("{}: no frame at t = {:.6f} s for the dense map", frames_.root().string(),
                 timestamp);
    return std::nullopt;
  }
  LoadedFrame loaded = frames_.load(next->second, BadFramePolicy::skip);
  if (const auto* bad = std::get_if<BadFrame>(&loaded)) {
    spdlog::warn("dense map: frame {} left out: {}: {}", bad->index, bad->file.string(),
                 bad->problem);
    return std::nullopt;
  }
  RgbdFrame frame = std::get<RgbdFrame>(std::move(loaded));
  if (frame.depth.empty()) {
    throw Error(frames_.root(), "the dense map needs depth images (an RGB-D sequence)");
  }
  if (registration_) {
    frame.depth = registration_->register_to_colour(frame.depth);
  }
  return frame;
}

}  // namespace stillslam
