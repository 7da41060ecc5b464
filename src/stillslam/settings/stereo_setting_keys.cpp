// The Stereo.* and Camera2.* keys: ORB-SLAM3's second camera and the transform between the
// two, where the calibration comes from, and the stereo matcher's depth limits.
#include <array>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/LU>

#include "stillslam/settings/setting_key_builders.hpp"

namespace stillslam {
namespace {

using namespace setting_keys;  // NOLINT(google-build-using-namespace): the table's vocabulary

SettingKey calibration_key() {
  return {"Stereo.calibration",
          {},
          "where a stereo run's calibration comes from: auto (the settings when they give "
          "Camera2.* or Camera.type Rectified, else the dataset's sensor.yaml files), dataset "
          "(EuRoC sensor.yaml, rectified) or settings (Camera2.* + Stereo.T_c1_c2 rectified, or "
          "a pair rectified already: Camera.* and Camera.bf)",
          false,
          [](Settings& s, const SettingValue& v) {
            const std::string name = v.as_string();
            if (name == "auto") {
              s.stereo.calibration = StereoCalibrationSource::automatic;
            } else if (name == "dataset") {
              s.stereo.calibration = StereoCalibrationSource::dataset;
            } else if (name == "settings") {
              s.stereo.calibration = StereoCalibrationSource::settings;
            } else {
              throw SettingValueProblem("must be auto, dataset or settings, got '" + name + "'");
            }
          },
          [](const Settings& s) {
            switch (s.stereo.calibration) {
              case StereoCalibrationSource::dataset:
                return std::string("dataset");
              case StereoCalibrationSource::settings:
                return std::string("settings");
              case StereoCalibrationSource::automatic:
                break;
            }
            return std::string("auto");
          }};
}

SettingKey transform_key() {
  return {"Stereo.T_c1_c2",
          {},
          "4x4 !!opencv-matrix mapping points from the right camera (Camera2) into the left "
          "(Camera1), ORB-SLAM3's; a rigid transform. On the command line: 16 numbers, commas",
          false,
          [](Settings& s, const SettingValue& v) {
            const std::vector<double> values = v.as_matrix(4, 4);
            const Eigen::Matrix4d m =
                Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(values.data());
            const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
            if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 ||
                r.determinant() < 0.0 ||
                (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
              throw SettingValueProblem(
                  "is not a rigid transform (rotation block not orthonormal or last row not "
                  "0 0 0 1)");
            }
            s.stereo.left_from_right = values;
          },
          [](const Settings& s) {
            std::string text;
            for (const double value : s.stereo.left_from_right) {
              text += (text.empty() ? "" : ",") + print_real(value);
            }
            return text;
          }};
}

}  // namespace

std::vector<SettingKey> stereo_setting_keys() {
  std::vector<SettingKey> keys;
  keys.push_back(calibration_key());
  struct RightCameraKey {
    const char* field;
    const char* help;
    Rule<double> rule;
    double RightCameraSettings::*member;
  };
  using R = RightCameraSettings;
  const std::array right_camera_keys = {
      RightCameraKey{"fx", "right camera focal length x (pixels), ORB-SLAM3 stereo; 0 = none",
                     kNonNegativeReal, &R::fx},
      RightCameraKey{"fy", "right camera focal length y (pixels)", kNonNegativeReal, &R::fy},
      RightCameraKey{"cx", "right camera principal point x (pixels)", kAnyReal, &R::cx},
      RightCameraKey{"cy", "right camera principal point y (pixels)", kAnyReal, &R::cy},
      RightCameraKey{"k1", "right camera radial distortion k1", kAnyReal, &R::k1},
      RightCameraKey{"k2", "right camera radial distortion k2", kAnyReal, &R::k2},
      RightCameraKey{"p1", "right camera tangential distortion p1", kAnyReal, &R::p1},
      RightCameraKey{"p2", "right camera tangential distortion p2", kAnyReal, &R::p2},
      RightCameraKey{"k3", "right camera radial distortion k3", kAnyReal, &R::k3}};
  for (const RightCameraKey& key : right_camera_keys) {
    keys.push_back(real_key(
        std::string("Camera2.") + key.field, {}, key.help,
        key.rule, [member = key.member](auto& s) -> auto& {
          return s.stereo.right_camera.*member;
        }));
  }
  keys.push_back(transform_key());
  keys.push_back(real_key(
      "Stereo.minDepth", {},
      "nearest depth a stereo match may have (m), bounding the disparity; 0 = one baseline "
      "(ORB-SLAM2)",
      kNonNegativeReal, [](auto& s) -> auto& { return s.stereo.matcher.min_depth; }));
  keys.push_back(real_key(
      "Stereo.maxDepth", {}, "farthest depth a stereo match may have (m); 0 = no limit",
      kNonNegativeReal, [](auto& s) -> auto& { return s.stereo.matcher.max_depth; }));
  return keys;
}

}  // namespace stillslam
