#pragma once
// Colours for the TSDF's surface points: the hash TSDF keeps no colour, so each point takes the
// mean colour of the keyframe pixels it projects to where that keyframe's (static) depth agrees
// with it, i.e. where the keyframe saw this surface and not something in front of it.
#include <vector>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/dense/tsdf_surface.hpp"

namespace stillslam {

class SurfaceColouring {
 public:
  // `agreement` (m): how far a keyframe's depth may be from the point's depth.
  SurfaceColouring(const SurfaceCloud& cloud, const PinholeCamera& camera, double agreement);

  void add(const DenseFrame& frame);
  // One BGR colour per point; grey for points no keyframe coloured.
  [[nodiscard]] std::vector<cv::Vec3b> colours() const;
  // Points that some keyframe coloured.
  [[nodiscard]] std::size_t coloured() const;

 private:
  const SurfaceCloud& cloud_;
  PinholeCamera camera_;
  double agreement_;
  std::vector<cv::Vec3f> sums_;
  std::vector<int> counts_;
};

}  // namespace stillslam
