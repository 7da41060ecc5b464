#include "stillslam/synth/synth_settings.hpp"

#include <cmath>
#include <limits>

#include "stillslam/util/error.hpp"

namespace stillslam::synth {
namespace {

void require(bool condition, const std::string& field, const std::string& problem) {
  if (!condition) {
    throw Error("synth settings: " + field + " " + problem);
  }
}

bool positive_finite(double value) {
  return std::isfinite(value) && value > 0.0;
}

}  // namespace

std::string_view to_string(SynthScenario scenario) {
  switch (scenario) {
    case SynthScenario::static_scene:
      return "static";
    case SynthScenario::dynamic:
      return "dynamic";
    case SynthScenario::loop:
      return "loop";
    case SynthScenario::weak_texture:
      return "weak_texture";
    case SynthScenario::crowd:
      return "crowd";
  }
  return "unknown";
}

SynthScenario parse_scenario(std::string_view name) {
  for (const auto scenario :
       {SynthScenario::static_scene, SynthScenario::dynamic, SynthScenario::loop,
        SynthScenario::weak_texture, SynthScenario::crowd}) {
    if (name == to_string(scenario)) {
      return scenario;
    }
  }
  throw Error("synth settings: scenario '" + std::string(name) +
              "' is unknown (expected static, dynamic, loop, weak_texture or crowd)");
}

std::string_view to_string(SynthLayout layout) {
  return layout == SynthLayout::euroc ? "euroc" : "tum";
}

SynthLayout parse_layout(std::string_view name) {
  for (const auto layout : {SynthLayout::tum, SynthLayout::euroc}) {
    if (name == to_string(layout)) {
      return layout;
    }
  }
  throw Error("synth settings: layout '" + std::string(name) +
              "' is unknown (expected tum or euroc)");
}

void SynthSettings::validate() const {
  require(positive_finite(stereo_baseline), "stereo_baseline", "must be positive");
  require(frames >= 1, "frames", "must be at least 1, got " + std::to_string(frames));
  require(positive_finite(fps), "fps", "must be positive, got " + std::to_string(fps));
  require(width >= 8 && height >= 8, "width/height",
          "must be at least 8 pixels, got " + std::to_string(width) + "x" + std::to_string(height));
  require(positive_finite(fx) && positive_finite(fy), "fx/fy", "must be positive");
  require(std::isfinite(cx) && std::isfinite(cy), "cx/cy", "must be finite");
  require(positive_finite(depth_factor), "depth_factor", "must be positive");
  require(positive_finite(max_depth), "max_depth", "must be positive");
  require(max_depth * depth_factor <= std::numeric_limits<std::uint16_t>::max(), "max_depth",
          "times depth_factor must fit in 16 bits (at most 65535)");
  require(std::isfinite(start_timestamp) && start_timestamp >= 0.0, "start_timestamp",
          "must be finite and non-negative");
  require(static_boxes >= 0 && static_boxes <= 12, "static_boxes", "must be in 0..12");
  require(moving_objects >= 0 && moving_objects <= 3, "moving_objects", "must be in 0..3");
  require(loop_revisit >= 0.0 && loop_revisit <= 1.0, "loop_revisit",
          "must be in [0, 1] revolutions, got " + std::to_string(loop_revisit));
  require(texel_size >= 0.0005 && texel_size <= 0.05, "texel_size",
          "must be in [0.0005, 0.05] metres");
  // A camera cannot expose for longer than the time between two of its frames.
  require(std::isfinite(exposure.exposure_s) && exposure.exposure_s >= 0.0 &&
              exposure.exposure_s <= 1.0 / fps,
          "exposure",
          "must be in [0, 1 / fps] seconds, got " + std::to_string(exposure.exposure_s));
  require(exposure.samples >= 2 && exposure.samples <= 64, "exposure.samples",
          "must be in 2..64, got " + std::to_string(exposure.samples));
  if (depth_noise.enabled) {
    require(depth_noise.sigma_base >= 0.0 && depth_noise.sigma_quadratic >= 0.0,
            "depth_noise.sigma_*", "must be non-negative");
    require(positive_finite(depth_noise.disparity_bf), "depth_noise.disparity_bf",
            "must be positive");
    require(depth_noise.disparity_step >= 0.0, "depth_noise.disparity_step",
            "must be non-negative");
  }
}

PinholeCamera SynthSettings::camera() const {
  return {fx, fy, cx, cy, width, height};
}

SynthSettings SynthSettings::with_image_size(int new_width, int new_height) const {
  SynthSettings scaled = *this;
  const double sx = static_cast<double>(new_width) / width;
  const double sy = static_cast<double>(new_height) / height;
  scaled.width = new_width;
  scaled.height = new_height;
  scaled.fx = fx * sx;
  scaled.fy = fy * sy;
  // Pixel centres sit at integers, so the image-plane origin is at -0.5.
  scaled.cx = (cx + 0.5) * sx - 0.5;
  scaled.cy = (cy + 0.5) * sy - 0.5;
  return scaled;
}

}  // namespace stillslam::synth
