#pragma once
// Ray-casting renderer of the synthetic room. Each pixel's centre ray is intersected
// analytically with every solid; the stored depth is the hit's z in the camera frame (not the
// ray length), exact up to the 16-bit quantisation round(z * depth_factor). Colour is the
// surface texture, low-passed by mip-mapping to the pixel's footprint on the surface, under
// mild Lambertian shading from one point light; pixels where the visible surface changes get
// 2x2 supersampled colour. Rows are rendered in parallel (TBB).
#include <cstdint>

#include <opencv2/core.hpp>

#include "stillslam/geometry/se3.hpp"
#include "stillslam/synth/scene.hpp"
#include "stillslam/synth/synth_settings.hpp"

namespace stillslam::synth {

struct SynthFrame {
  cv::Mat colour;  // CV_8UC3, BGR (cv::imwrite stores it as a true-colour PNG)
  cv::Mat depth;   // CV_16UC1, round(z * depth_factor); 0 = no hit, beyond max_depth or dropout
  cv::Mat mask;    // CV_8UC1, 255 where a moving object is seen, 0 elsewhere
};

// Shading constants: light = ambient + diffuse * max(0, n . l).
struct ShadingSettings {
  float ambient = 0.62F;
  float diffuse = 0.38F;
};

class FrameRenderer {
 public:
  // Keeps references: `scene` must outlive the renderer.
  FrameRenderer(const Scene& scene, const SynthSettings& settings, ShadingSettings shading = {});

  // Renders the view from `T_world_camera` with the movers where they are at `time` (seconds
  // since the first frame). `noise_key` seeds the optional depth noise of this frame.
  [[nodiscard]] SynthFrame render(const SE3& T_world_camera, double time,
                                  std::uint64_t noise_key) const;

 private:
  const Scene& scene_;
  SynthSettings settings_;
  ShadingSettings shading_;
};

}  // namespace stillslam::synth
