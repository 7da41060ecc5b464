#include "stillslam/dense/tsdf_surface.hpp"

#include <cmath>

namespace stillslam {
namespace {

cv::Matx44f to_matx(const SE3& pose) {
  const Eigen::Matrix4d m = pose.matrix();
  cv::Matx44f out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      out(r, c) = static_cast<float>(m(r, c));
    }
  }
  return out;
}

}  // namespace

TsdfSurface::TsdfSurface(const DenseSettings& settings, const PinholeCamera& camera)
    : intrinsics_(static_cast<float>(camera.fx()), static_cast<float>(camera.fy()),
                  static_cast<float>(camera.cx()), static_cast<float>(camera.cy())) {
  // (The VolumeParams overload of makeVolume is not exported by OpenCV 4.6.) The volume's
  // origin is the world's: a hash table has no bounds to place; the resolution is unused by it.
  const cv::kinfu::VolumeParams defaults =
      *cv::kinfu::VolumeParams::defaultParams(cv::kinfu::VolumeType::HASHTSDF);
  volume_ = cv::kinfu::makeVolume(
      cv::kinfu::VolumeType::HASHTSDF, static_cast<float>(settings.voxel_size), cv::Matx44f::eye(),
      defaults.raycastStepFactor, static_cast<float>(settings.truncation), settings.max_weight,
      static_cast<float>(settings.max_depth), defaults.resolution);
}

void TsdfSurface::integrate(const DenseFrame& frame) {
  // Depth in metres already (depth factor 1); the pose is camera-to-world, as KinectFusion's.
  volume_->integrate(frame.depth, 1.0F, to_matx(frame.camera_to_world), intrinsics_, frames_++);
}

SurfaceCloud TsdfSurface::extract() const {
  cv::Mat points;
  cv::Mat normals;
  volume_->fetchPointsNormals(points, normals);
  SurfaceCloud cloud;
  const auto count = static_cast<std::size_t>(points.total());
  cloud.points.reserve(count);
  cloud.normals.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const auto& p = points.at<cv::Vec4f>(static_cast<int>(i));
    const auto& n = normals.at<cv::Vec4f>(static_cast<int>(i));
    if (!std::isfinite(p[0]) || !std::isfinite(n[0])) {
      continue;
    }
    cloud.points.emplace_back(p[0], p[1], p[2]);
    cloud.normals.emplace_back(n[0], n[1], n[2]);
  }
  return cloud;
}

}  // namespace stillslam
