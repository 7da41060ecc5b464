#include "stillslam/settings/settings_registry.hpp"

#include "stillslam/settings/setting_key_builders.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace stillslam {
namespace {

using namespace setting_keys;  // NOLINT(google-build-using-namespace): the table's vocabulary

// PinholeCamera is immutable; keys edit a copy of its parameters and rebuild it.
struct CameraParameters {
  double fx, fy, cx, cy;
  double width, height;  // integers, held as double so one member pointer type fits all
  double k1, k2, p1, p2, k3;

  static CameraParameters of(const PinholeCamera& c) {
    const auto& d = c.distortion();
    return {c.fx(),
            c.fy(),
            c.cx(),
            c.cy(),
            static_cast<double>(c.width()),
            static_cast<double>(c.height()),
            d.k1,
            d.k2,
            d.p1,
            d.p2,
            d.k3};
  }
  [[nodiscard]] PinholeCamera build() const {
    return PinholeCamera(fx, fy, cx, cy, static_cast<int>(width), static_cast<int>(height),
                         RadialTangentialDistortion{k1, k2, p1, p2, k3});
  }
};

using CameraMember = double CameraParameters::*;

SettingKey camera_real(std::string name, std::vector<std::string> aliases, std::string help,
                       CameraMember member, Rule<double> rule, bool required) {
  return {std::move(name),
          std::move(aliases),
          std::move(help),
          required,
          [member, rule](Settings& s, const SettingValue& v) {
            const double value = v.as_real();
            check(rule, value);
            auto parameters = CameraParameters::of(s.camera.camera);
            parameters.*member = value;
            s.camera.camera = parameters.build();
          },
          [member](const Settings& s) {
            return print_real(CameraParameters::of(s.camera.camera).*member);
          }};
}

SettingKey camera_size(std::string name, std::string help, CameraMember member) {
  return {std::move(name),
          {},
          std::move(help),
          true,
          [member](Settings& s, const SettingValue& v) {
            const int value = to_int(v.as_integer());
            check(kAtLeastOne, static_cast<std::int64_t>(value));
            auto parameters = CameraParameters::of(s.camera.camera);
            parameters.*member = value;
            s.camera.camera = parameters.build();
          },
          [member](const Settings& s) {
            return std::to_string(static_cast<int>(CameraParameters::of(s.camera.camera).*member));
          }};
}

SettingKey camera_type_key() {
  return {"Camera.type",
          {},
          "camera model: \"PinHole\" (radial-tangential distortion) or \"Rectified\" (no "
          "distortion); ORB-SLAM3's fisheye \"KannalaBrandt8\" is not supported",
          false,
          [](Settings& s, const SettingValue& v) {
            const std::string type = v.as_string();
            if (type == "PinHole") {
              s.camera.model = CameraModel::pinhole;
            } else if (type == "Rectified") {
              s.camera.model = CameraModel::rectified;
            } else {
              throw SettingValueProblem("must be \"PinHole\" or \"Rectified\", got \"" + type +
                                        "\" (stillslam has no fisheye camera model)");
            }
          },
          [](const Settings& s) {
            return std::string(s.camera.model == CameraModel::rectified ? "Rectified" : "PinHole");
          }};
}

SettingKey stereo_baseline_key() {
  // ORB-SLAM3 gives the baseline in metres and derives bf = b * fx (Settings::readRGBD).
  return {"Stereo.b",
          {},
          "baseline in metres (ORB-SLAM3); stored as Camera.bf = Stereo.b * Camera.fx, with "
          "the fx in effect when it is applied",
          false,
          [](Settings& s, const SettingValue& v) {
            const double baseline = v.as_real();
            check(kPositive, baseline);
            s.camera.bf = baseline * s.camera.camera.fx();  // load_settings checks Camera.bf
          },
          [](const Settings& s) { return print_real(s.camera.bf / s.camera.camera.fx()); }};
}

SettingKey flag_key() {
  return {"Camera.RGB",
          {},
          "colour order of the image files: 1 = RGB, 0 = BGR (ORB-SLAM's meaning; it picks "
          "RGB2GRAY or BGR2GRAY for the grey image)",
          false,
          [](Settings& s, const SettingValue& v) { s.camera.colour_order_rgb = v.as_flag(); },
          [](const Settings& s) { return std::string(s.camera.colour_order_rgb ? "1" : "0"); }};
}

SettingKey tracker_key() {
  return {"Run.tracker",
          {},
          "which tracker drives `stillslam run`: slam (the SLAM system, default) or "
          "rgbd-odometry (OpenCV RGB-D odometry baseline)",
          false,
          [](Settings& s, const SettingValue& v) {
            const std::string name = v.as_string();
            if (name == "slam") {
              s.run.tracker = TrackerKind::slam;
            } else if (name == "rgbd-odometry") {
              s.run.tracker = TrackerKind::rgbd_odometry;
            } else {
              throw SettingValueProblem("must be slam or rgbd-odometry, got '" + name + "'");
            }
          },
          [](const Settings& s) {
            return std::string(s.run.tracker == TrackerKind::slam ? "slam" : "rgbd-odometry");
          }};
}

// A 0/1 switch of the run (RunSettings), written back as "0" or "1".
SettingKey run_flag_key(const char* name, const char* help, bool RunSettings::*flag) {
  return {name,
          {},
          help,
          false,
          [flag](Settings& s, const SettingValue& v) { s.run.*flag = v.as_flag(); },
          [flag](const Settings& s) { return std::string(s.run.*flag ? "1" : "0"); }};
}

SettingKey threshold_mode_key() {
  return {
      "ORBextractor.thresholdMode",
      {},
      "FAST threshold per cell: fixed (ORB-SLAM's iniThFAST/minThFAST) or adaptive "
      "(KSW entropy + local contrast, enhanced-YOLOv7 paper eqs 1-7)",
      false,
      [](Settings& s, const SettingValue& v) {
        const std::string mode = v.as_string();
        if (mode == "fixed") {
          s.orb.threshold_mode = FastThresholdMode::fixed;
        } else if (mode == "adaptive") {
          s.orb.threshold_mode = FastThresholdMode::adaptive;
        } else {
          throw SettingValueProblem("must be fixed or adaptive, got '" + mode + "'");
        }
      },
      [](const Settings& s) {
        return std::string(s.orb.threshold_mode == FastThresholdMode::fixed ? "fixed" : "adaptive");
      }};
}

SettingKey vocabulary_key() {
  return {"Loop.vocabulary",
          {},
          "bag-of-words vocabulary file (stillslam vocab train); empty = the shipped one",
          false,
          [](Settings& s, const SettingValue& v) { s.run.vocabulary = v.as_string(); },
          [](const Settings& s) { return s.run.vocabulary.string(); }};
}

std::vector<SettingKey> make_keys() {
  using M = CameraParameters;
  std::vector<SettingKey> keys;
  keys.push_back(camera_type_key());
  keys.push_back(camera_real("Camera.fx", {"Camera1.fx"}, "focal length x (pixels), > 0", &M::fx,
                             kPositive, true));
  keys.push_back(camera_real("Camera.fy", {"Camera1.fy"}, "focal length y (pixels), > 0", &M::fy,
                             kPositive, true));
  keys.push_back(camera_real("Camera.cx", {"Camera1.cx"},
                             "principal point x (pixels), inside the image", &M::cx, kAnyReal,
                             true));
  keys.push_back(camera_real("Camera.cy", {"Camera1.cy"},
                             "principal point y (pixels), inside the image", &M::cy, kAnyReal,
                             true));
  keys.push_back(
      camera_real("Camera.k1", {"Camera1.k1"}, "radial distortion k1", &M::k1, kAnyReal, false));
  keys.push_back(
      camera_real("Camera.k2", {"Camera1.k2"}, "radial distortion k2", &M::k2, kAnyReal, false));
  keys.push_back(camera_real("Camera.p1", {"Camera1.p1"}, "tangential distortion p1", &M::p1,
                             kAnyReal, false));
  keys.push_back(camera_real("Camera.p2", {"Camera1.p2"}, "tangential distortion p2", &M::p2,
                             kAnyReal, false));
  keys.push_back(camera_real("Camera.k3", {"Camera1.k3"}, "radial distortion k3 (optional, 0)",
                             &M::k3, kAnyReal, false));
  keys.push_back(camera_size("Camera.width", "image width (pixels), >= 1", &M::width));
  keys.push_back(camera_size("Camera.height", "image height (pixels), >= 1", &M::height));
  keys.push_back(real_key(
      "Camera.fps", {}, "frame rate (Hz), > 0", kPositive,
      [](auto& s) -> auto& { return s.camera.fps; }));
  keys.push_back(real_key(
      "Camera.bf", {}, "baseline (m) times fx: the RGB-D \"virtual baseline\", > 0", kPositive,
      [](auto& s) -> auto& { return s.camera.bf; }));
  keys.push_back(stereo_baseline_key());
  keys.push_back(flag_key());
  keys.push_back(real_key(
      "DepthMapFactor", {"RGBD.DepthMapFactor"},
      "raw 16-bit depth / factor = metres (TUM, Bonn 5000; 7-Scenes 1000), > 0", kPositive,
      [](auto& s) -> auto& { return s.depth.depth_map_factor; }));
  struct DepthCameraKey {
    const char* field;
    const char* help;
    Rule<double> rule;
    double DepthCameraSettings::*member;
  };
  using DC = DepthCameraSettings;
  const std::array depth_camera_keys = {
      DepthCameraKey{"fx",
                     "depth camera focal length x (pixels) when depth is not registered to "
                     "colour (7-Scenes, raw Kinect v1); 0 = depth already registered (default)",
                     kNonNegativeReal, &DC::fx},
      DepthCameraKey{"fy", "depth camera focal length y (pixels), > 0 when DepthCamera.fx is",
                     kNonNegativeReal, &DC::fy},
      DepthCameraKey{"cx", "depth camera principal point x (pixels)", kAnyReal, &DC::cx},
      DepthCameraKey{"cy", "depth camera principal point y (pixels)", kAnyReal, &DC::cy},
      DepthCameraKey{"tx", "depth camera origin in the colour camera frame, x (m)", kAnyReal,
                     &DC::tx},
      DepthCameraKey{"ty", "depth camera origin in the colour camera frame, y (m)", kAnyReal,
                     &DC::ty},
      DepthCameraKey{"tz", "depth camera origin in the colour camera frame, z (m)", kAnyReal,
                     &DC::tz},
      DepthCameraKey{"rx", "depth-to-colour rotation vector, x (rad)", kAnyReal, &DC::rx},
      DepthCameraKey{"ry", "depth-to-colour rotation vector, y (rad)", kAnyReal, &DC::ry},
      DepthCameraKey{"rz", "depth-to-colour rotation vector, z (rad)", kAnyReal, &DC::rz}};
  for (const DepthCameraKey& key : depth_camera_keys) {
    keys.push_back(real_key(
        std::string("DepthCamera.") + key.field, {}, key.help,
        key.rule, [member = key.member](auto& s) -> auto& {
          return s.depth.depth_camera.*member;
        }));
  }
  keys.push_back(real_key(
      "ThDepth", {"Stereo.ThDepth"},
      "close/far point threshold in baselines (depth < ThDepth * bf / fx is "
      "close), > 0",
      kPositive, [](auto& s) -> auto& { return s.depth.th_depth; }));
  keys.push_back(int_key(
      "ORBextractor.nFeatures", "ORB features per image, >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.orb.n_features; }));
  keys.push_back(real_key(
      "ORBextractor.scaleFactor", {}, "scale between pyramid levels, > 1", kGreaterThanOne,
      [](auto& s) -> auto& { return s.orb.scale_factor; }));
  keys.push_back(int_key(
      "ORBextractor.nLevels", "pyramid levels, >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.orb.n_levels; }));
  keys.push_back(int_key(
      "ORBextractor.iniThFAST", "FAST threshold tried first, >= 1", kAtLeastOne,
      [](auto& s) -> auto& { return s.orb.ini_th_fast; }));
  keys.push_back(int_key(
      "ORBextractor.minThFAST", "FAST threshold for cells without corners, 1..iniThFAST",
      kAtLeastOne, [](auto& s) -> auto& { return s.orb.min_th_fast; }));
  keys.push_back(tracker_key());
  keys.push_back(vocabulary_key());
  keys.push_back(run_flag_key("Loop.enabled", "1 = detect and close loops (default), 0 = never",
                              &RunSettings::loop_closing));
  keys.push_back(run_flag_key(
      "Mapping.finalBundleAdjustment",
      "1 = a global bundle adjustment of the whole map when the run ends (default), 0 = none",
      &RunSettings::final_bundle_adjustment));
  keys.push_back(real_key(
      "Tracking.maxFrameGap", {},
      "consecutive frames further apart than this (s) mean missing frames: the next one is "
      "relocalised instead of tracked from the last pose, > 0",
      kPositive, [](auto& s) -> auto& { return s.run.max_frame_gap_s; }));
  keys.push_back(int_key(
      "Map.sessionRelocFrames",
      "with --load-map and without --localize: frames a session tries to relocalise into the "
      "loaded map before it starts a map of its own, merged when a place recognition links "
      "them; 0 = never start one",
      kNonNegative, [](auto& s) -> auto& { return s.run.session_reloc_frames; }));
  keys.push_back(threshold_mode_key());
  keys.push_back(int_key(
      "Run.prefetchFrames", "frames decoded ahead on a background thread, 0 = decode inline",
      kNonNegative, [](auto& s) -> auto& { return s.run.prefetch_frames; }));
  keys.push_back(real_key(
      "Run.associationMaxDifference", {},
      "rgb.txt/depth.txt association window (s) when there is no "
      "associations.txt, > 0",
      kPositive, [](auto& s) -> auto& { return s.run.association_max_difference; }));
  keys.push_back(real_key(
      "RgbdOdometry.minDepth", {}, "depth below this is ignored by the RGB-D odometry (m), > 0",
      kPositive, [](auto& s) -> auto& { return s.rgbd_odometry.min_depth; }));
  keys.push_back(real_key(
      "RgbdOdometry.maxDepth", {},
      "depth above this is ignored by the RGB-D odometry (m), > minDepth", kPositive,
      [](auto& s) -> auto& { return s.rgbd_odometry.max_depth; }));
  keys.push_back(real_key(
      "RgbdOdometry.maxDepthDiff", {}, "largest depth difference of a correspondence (m), > 0",
      kPositive, [](auto& s) -> auto& { return s.rgbd_odometry.max_depth_diff; }));
  keys.push_back(int_key(
      "RgbdOdometry.maxPointsPartPercent",
      "percent of the image's pixels used as odometry points, 1..100", kPercent,
      [](auto& s) -> auto& { return s.rgbd_odometry.max_points_part_percent; }));
  for (auto* group : {&stereo_setting_keys, &semantic_setting_keys, &enhance_setting_keys,
                      &line_setting_keys, &monocular_setting_keys, &dense_setting_keys,
                      &viewer_setting_keys, &report_setting_keys, &portrait_setting_keys}) {
    for (SettingKey& key : (*group)()) {
      keys.push_back(std::move(key));
    }
  }
  return keys;
}

// Keys that ORB-SLAM2/3 settings files carry and stillslam has no use for.
constexpr std::array kIgnoredKeys = {
    // ORB-SLAM3 format marker.
    "File.version",
    // Pangolin viewer (ORB-SLAM2 and 3).
    "Viewer.KeyFrameSize", "Viewer.KeyFrameLineWidth", "Viewer.GraphLineWidth", "Viewer.PointSize",
    "Viewer.CameraSize", "Viewer.CameraLineWidth", "Viewer.ViewpointX", "Viewer.ViewpointY",
    "Viewer.ViewpointZ", "Viewer.ViewpointF", "Viewer.imageViewScale",
    // Fisheye cameras and ORB-SLAM2's precomputed rectification (stillslam rectifies itself).
    "Camera.bFishEye", "Camera1.k4", "Camera1.overlappingBegin", "Camera1.overlappingEnd",
    "Camera2.k4", "Camera2.overlappingBegin", "Camera2.overlappingEnd", "Camera2.width",
    "Camera2.height", "LEFT.height", "LEFT.width", "LEFT.D", "LEFT.K", "LEFT.R", "LEFT.Rf",
    "LEFT.P", "RIGHT.height", "RIGHT.width", "RIGHT.D", "RIGHT.K", "RIGHT.R", "RIGHT.P",
    // Inertial sensor (ORB-SLAM3's visual-inertial modes).
    "IMU.NoiseGyro", "IMU.NoiseAcc", "IMU.GyroWalk", "IMU.AccWalk", "IMU.Frequency", "IMU.T_b_c1",
    "IMU.InsertKFsWhenLost", "IMU.fastInit", "Tbc",
    // ORB-SLAM3 atlas files and system switches.
    "System.LoadAtlasFromFile", "System.SaveAtlasToFile", "System.thFarPoints",
    "System.activeLoopClosing", "loopClosing"};

// Families of keys whose members vary between ORB-SLAM forks (LoopClosing.CPU, ...).
constexpr std::array kIgnoredPrefixes = {"LoopClosing."};

// ORB-SLAM3 resizes the images for these; stillslam uses the images as they are.
constexpr std::array kUnsupportedKeys = {"Camera.newWidth", "Camera.newHeight",
                                         "Camera.imageScale"};

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) {
    row[j] = j;
  }
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

bool SettingKey::answers_to(std::string_view key) const {
  return name == key || std::find(aliases.begin(), aliases.end(), key) != aliases.end();
}

const std::vector<SettingKey>& settings_keys() {
  static const std::vector<SettingKey> keys = make_keys();  // immutable table
  return keys;
}

const SettingKey* find_setting_key(std::string_view name) {
  for (const auto& key : settings_keys()) {
    if (key.answers_to(name)) {
      return &key;
    }
  }
  return nullptr;
}

std::optional<ForeignKeyKind> classify_foreign_key(std::string_view name) {
  if (std::find(kIgnoredKeys.begin(), kIgnoredKeys.end(), name) != kIgnoredKeys.end()) {
    return ForeignKeyKind::ignored;
  }
  for (std::string_view prefix : kIgnoredPrefixes) {
    if (name.starts_with(prefix)) {
      return ForeignKeyKind::ignored;
    }
  }
  if (std::find(kUnsupportedKeys.begin(), kUnsupportedKeys.end(), name) != kUnsupportedKeys.end()) {
    return ForeignKeyKind::unsupported;
  }
  return std::nullopt;
}

std::optional<std::string> closest_setting_key(std::string_view name) {
  const std::string wanted = lower(name);
  std::optional<std::string> best;
  std::size_t best_distance = 4;  // farther than 3 edits is no longer a typo
  for (const auto& key : settings_keys()) {
    std::vector<std::string_view> names{key.name};
    names.insert(names.end(), key.aliases.begin(), key.aliases.end());
    for (std::string_view candidate : names) {
      // The distance is at least the length difference: skipping those candidates keeps a long
      // unknown key (a garbled file, fuzz/overrides_fuzzer's inputs) from costing its length
      // times every key's.
      const std::size_t length_gap = wanted.size() > candidate.size()
                                         ? wanted.size() - candidate.size()
                                         : candidate.size() - wanted.size();
      if (length_gap >= best_distance) {
        continue;
      }
      const std::size_t distance = edit_distance(wanted, lower(candidate));
      if (distance < best_distance) {
        best_distance = distance;
        best = std::string(candidate);
      }
    }
  }
  return best;
}

}  // namespace stillslam
