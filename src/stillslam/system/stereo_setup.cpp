#include "stillslam/system/stereo_setup.hpp"

#include <fmt/format.h>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

std::string settings_name(const Settings& settings) {
  return settings.source_file.empty() ? std::string("settings") : settings.source_file.string();
}

StereoRectification from_settings(const Settings& settings) {
  const std::string where = settings_name(settings);
  const PinholeCamera& left = settings.camera.camera;
  if (!settings.stereo.right_camera.given()) {
    if (!settings.keys_given.contains("Camera.bf") && !settings.keys_given.contains("Stereo.b")) {
      throw Error(where,
                  "a rectified stereo pair needs its baseline: give Camera.bf (ORB-SLAM2) "
                  "or Stereo.b (ORB-SLAM3), or Camera2.* and Stereo.T_c1_c2 to rectify");
    }
    return StereoRectification::already_rectified(left, settings.camera.bf);
  }
  if (!settings.keys_given.contains("Stereo.T_c1_c2")) {
    throw Error(where,
                "key 'Stereo.T_c1_c2' is required with Camera2.*: the transform from the "
                "right camera to the left one");
  }
  const RightCameraSettings& r = settings.stereo.right_camera;
  if (!(r.fy > 0.0)) {
    throw Error(where, fmt::format("key 'Camera2.fy' must be > 0 when 'Camera2.fx' = {} gives "
                                   "the right camera",
                                   r.fx));
  }
  StereoCalibration calibration;
  calibration.left = left;
  calibration.right = PinholeCamera(r.fx, r.fy, r.cx, r.cy, left.width(), left.height(),
                                    {r.k1, r.k2, r.p1, r.p2, r.k3});
  Eigen::Matrix4d matrix;
  for (int i = 0; i < 16; ++i) {
    matrix(i / 4, i % 4) = settings.stereo.left_from_right[static_cast<std::size_t>(i)];
  }
  calibration.left_from_right = SE3::from_matrix(matrix);
  return StereoRectification::from_calibration(calibration, where);
}

StereoRectification from_dataset(const EurocDataset& dataset) {
  const StereoCalibration calibration{dataset.left_camera().camera, dataset.right_camera().camera,
                                      dataset.left_from_right()};
  return StereoRectification::from_calibration(
      calibration, fmt::format("{} and {}", (dataset.root() / "cam0" / "sensor.yaml").string(),
                               (dataset.root() / "cam1" / "sensor.yaml").string()));
}

}  // namespace

StereoRectification setup_stereo(Settings& settings, const EurocDataset& dataset) {
  StereoCalibrationSource source = settings.stereo.calibration;
  if (source == StereoCalibrationSource::automatic) {
    source = settings.stereo.right_camera.given() || settings.camera.model == CameraModel::rectified
                 ? StereoCalibrationSource::settings
                 : StereoCalibrationSource::dataset;
  }
  StereoRectification rectification =
      source == StereoCalibrationSource::settings ? from_settings(settings) : from_dataset(dataset);
  const PinholeCamera& images = dataset.left_camera().camera;
  const PinholeCamera& camera = rectification.camera();
  if (camera.width() != images.width() || camera.height() != images.height()) {
    throw Error(settings_name(settings),
                fmt::format("the stereo camera is {}x{} but the images of {} are {}x{} "
                            "(cam0/sensor.yaml resolution)",
                            camera.width(), camera.height(), dataset.root().string(),
                            images.width(), images.height()));
  }
  settings.camera.camera = camera;
  settings.camera.bf = rectification.bf();
  return rectification;
}

Trajectory in_left_camera(Trajectory trajectory, const StereoRectification& rectification) {
  const SE3 rectified_from_left = rectification.left_from_rectified().inverse();
  for (StampedPose& stamped : trajectory) {
    stamped.pose = stamped.pose * rectified_from_left;
  }
  return trajectory;
}

}  // namespace stillslam
