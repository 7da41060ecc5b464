#pragma once
// The surface of the static scene as a truncated signed distance field: OpenCV contrib's
// KinectFusion volume (cv::kinfu::Volume, hash-table TSDF: voxel blocks are allocated only
// near observed surfaces, so a room costs what its surfaces cost, not its bounding box).
// Newcombe et al., KinectFusion (ISMAR 2011), eq. 11-13: each voxel keeps a running weighted
// average of the truncated projective distance, capped at maxWeight.
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/rgbd/volume.hpp>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/dense/dense_frame.hpp"

namespace stillslam {

// Points on the zero crossing of the TSDF with their normals (world frame), and colours
// (BGR, one per point) once coloured.
struct SurfaceCloud {
  std::vector<cv::Point3f> points;
  std::vector<cv::Point3f> normals;
  std::vector<cv::Vec3b> colours;

  [[nodiscard]] std::size_t size() const { return points.size(); }
};

class TsdfSurface {
 public:
  TsdfSurface(const DenseSettings& settings, const PinholeCamera& camera);

  void integrate(const DenseFrame& frame);
  // The zero crossings with normals; colours empty.
  [[nodiscard]] SurfaceCloud extract() const;

 private:
  cv::kinfu::Intr intrinsics_;
  cv::Ptr<cv::kinfu::Volume> volume_;
  int frames_ = 0;
};

}  // namespace stillslam
