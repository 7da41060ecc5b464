#pragma once
// A picture of a point cloud from a virtual pinhole camera: each point a square splat of its
// surface size in pixels, nearest wins (z-buffer), lit by its normal so that the shapes read.
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stillslam/dense/tsdf_surface.hpp"

namespace stillslam {

struct SplatView {
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();
  Eigen::Vector3d target = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d up = -Eigen::Vector3d::UnitY();  // camera y points down, as the map's
  double horizontal_fov_deg = 70.0;
  cv::Size size{800, 600};
};

// A view from behind and above the cloud's centre, looking at it along the map's z axis (the
// first keyframe's viewing direction), `up` being the first keyframe's up.
[[nodiscard]] SplatView overview(const SurfaceCloud& cloud, cv::Size size);

// BGR picture, white where no point lands. `point_size` (m): a splat's edge.
[[nodiscard]] cv::Mat render_splats(const SurfaceCloud& cloud, const SplatView& view,
                                    double point_size);

}  // namespace stillslam
