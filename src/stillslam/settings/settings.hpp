#pragma once
// Typed settings of a run. ORB-SLAM2/3 settings files (OpenCV FileStorage %YAML:1.0) fill the
// camera, depth and ORB sections unchanged; stillslam's own options live in the same file under
// their own keys and can be overridden from the command line with the same names.
#include <filesystem>
#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/dense/dense_settings.hpp"
#include "stillslam/dynamics/dynamics_settings.hpp"
#include "stillslam/enhance/enhance_settings.hpp"
#include "stillslam/features/line_settings.hpp"
#include "stillslam/features/orb_settings.hpp"
#include "stillslam/features/stereo_matcher.hpp"
#include "stillslam/report/report_settings.hpp"
#include "stillslam/semantics/class_policy.hpp"
#include "stillslam/semantics/instance_masks.hpp"
#include "stillslam/semantics/object_detector.hpp"
#include "stillslam/semantics/portrait_mask_settings.hpp"
#include "stillslam/tracking/monocular_initializer_settings.hpp"
#include "stillslam/viewer/viewer_settings.hpp"

namespace stillslam {

// Camera.type: ORB-SLAM3's "PinHole" (distorted pinhole) or "Rectified" (ideal pinhole: the
// distortion coefficients are ignored, as ORB-SLAM3 does). Fisheye models are not supported.
enum class CameraModel { pinhole, rectified };

struct CameraSettings {
  CameraModel model = CameraModel::pinhole;  // Camera.type
  PinholeCamera camera;  // Camera.fx fy cx cy k1 k2 p1 p2 k3 width height (or Camera1.*)
  double fps = 30.0;     // Camera.fps
  double bf = 40.0;      // Camera.bf: baseline (m) times fx, the stereo/RGB-D "virtual baseline"
  bool colour_order_rgb = true;  // Camera.RGB: 1 = images are RGB, 0 = BGR (ORB-SLAM's meaning)
};

// DepthCamera.*: the depth camera of a sensor whose depth images are not registered to colour
// (7-Scenes, raw Kinect v1). fx = 0 (the default) means the depth is already registered, as in
// TUM RGB-D, Bonn and every ORB-SLAM settings file.
struct DepthCameraSettings {
  double fx = 0.0;  // DepthCamera.fx (pixels); 0 = registered depth
  double fy = 0.0;  // DepthCamera.fy
  double cx = 0.0;  // DepthCamera.cx
  double cy = 0.0;  // DepthCamera.cy
  // DepthCamera.tx ty tz (m) and rx ry rz (rotation vector, rad): p_colour = R p_depth + t.
  double tx = 0.0, ty = 0.0, tz = 0.0;
  double rx = 0.0, ry = 0.0, rz = 0.0;

  [[nodiscard]] bool enabled() const { return fx > 0.0; }
};

struct DepthSettings {
  double depth_map_factor = 5000.0;  // DepthMapFactor: raw 16-bit value / factor = metres
  double th_depth = 40.0;            // ThDepth: close/far point threshold in baselines
  DepthCameraSettings depth_camera;
};

// Where a stereo run takes its calibration from (Stereo.calibration).
enum class StereoCalibrationSource {
  automatic,  // "auto": the settings when they give Camera2.* or Camera.type "Rectified",
              // else the dataset's own files (EuRoC's mav0/cam0,cam1/sensor.yaml)
  dataset,    // "dataset": the EuRoC sensor.yaml files, rectified with OpenCV
  settings,   // "settings": Camera2.* + Stereo.T_c1_c2 rectified with OpenCV, or without
              // Camera2.* a pair rectified already with Camera.* and Camera.bf (ORB-SLAM2)
};

// The right camera of ORB-SLAM3's stereo files (Camera2.*); fx = 0 when the file has none.
struct RightCameraSettings {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;

  [[nodiscard]] bool given() const { return fx > 0.0; }
};

struct StereoSettings {
  StereoCalibrationSource calibration = StereoCalibrationSource::automatic;
  RightCameraSettings right_camera;
  // Stereo.T_c1_c2, row-major 4x4: maps points from the right camera into the left one.
  std::vector<double> left_from_right = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  StereoMatcherSettings matcher;  // Stereo.minDepth, Stereo.maxDepth
};

// Which tracker drives `stillslam run`.
// slam: the ORB-SLAM-class system; rgbd_odometry: the dense odometry baseline.
enum class TrackerKind { slam, rgbd_odometry };

struct RgbdOdometrySettings {
  double min_depth = 0.2;           // RgbdOdometry.minDepth (m): nearer depth is ignored
  double max_depth = 4.0;           // RgbdOdometry.maxDepth (m): farther depth is ignored
  double max_depth_diff = 0.07;     // RgbdOdometry.maxDepthDiff (m): correspondence gate
  int max_points_part_percent = 7;  // RgbdOdometry.maxPointsPartPercent: passed to cv::rgbd / 100
};

struct RunSettings {
  TrackerKind tracker = TrackerKind::slam;   // Run.tracker
  int prefetch_frames = 4;                   // Run.prefetchFrames: 0 disables prefetch
  double association_max_difference = 0.02;  // Run.associationMaxDifference (s)
  // Loop.vocabulary: the bag-of-words vocabulary file; empty = the one shipped with stillslam.
  std::filesystem::path vocabulary;
  bool loop_closing = true;  // Loop.enabled: 0 turns loop detection and correction off
  // Mapping.finalBundleAdjustment: one global bundle adjustment of the whole map when the run
  // ends, before the trajectory is written (every frame's pose follows its keyframe).
  bool final_bundle_adjustment = true;
  // Tracking.maxFrameGap (s): consecutive frames further apart mean missing frames, and the
  // next one is relocalised instead of tracked from the last pose.
  double max_frame_gap_s = 1.0;
  // Map.sessionRelocFrames: with --load-map and without --localize, a session that has not
  // relocalised after this many frames starts a map of its own, merged into the loaded one when
  // place recognition links them; 0 = keep trying to relocalise.
  int session_reloc_frames = 10;
};

struct Settings {
  CameraSettings camera;
  DepthSettings depth;
  StereoSettings stereo;
  OrbExtractorSettings orb;
  RgbdOdometrySettings rgbd_odometry;
  RunSettings run;
  // Semantics.*: the object detector, the class policy and the instance masks.
  DetectorSettings detector;
  ClassPolicy class_policy = ClassPolicy::ypl();
  InstanceMaskSettings masks;
  PortraitMaskSettings portrait;  // Semantics.portrait*: people's masks on frames without depth
  DynamicsSettings dynamics;      // Dynamics.*
  DeblurSettings enhance;         // Enhance.*: image enhancement before tracking
  LineSettings lines;             // Lines.*: line features (YPL-SLAM), off by default
  MonocularInitializerSettings monocular_initializer;  // Initializer.*: monocular runs
  DenseSettings dense;    // Dense.*: the dense map after the run, off by default
  ViewerSettings viewer;  // Viewer.*: the browser viewer (run --viewer)
  ReportSettings report;  // Report.*: the frame thumbnails a run keeps for report.html

  std::filesystem::path source_file;  // empty when built from defaults
  // Primary names (see describe()) of the keys that the file or an override set; every other
  // key holds its default. Lets a consumer insist on a key, see require_keys().
  std::set<std::string> keys_given;
};

struct SettingsLoadResult {
  Settings settings;
  std::vector<std::string> warnings;  // e.g. unknown keys, each naming the file and key
};

// Reads an ORB-SLAM2/ORB-SLAM3 settings file. Throws stillslam::Error naming the file and key
// for unreadable files, wrong types and invalid values (negative focal length, zero depth
// factor, ...). Unknown keys are reported as warnings, not errors.
SettingsLoadResult load_settings(const std::filesystem::path& file);

// Applies "Key=Value" overrides (same key names as the file) on top of `settings`.
// Throws stillslam::Error naming the key for unknown keys and invalid values.
void apply_overrides(Settings& settings, const std::vector<std::string>& key_values);

// Every key with its current value, for stats.json and --help text. Values are printed so that
// apply_overrides() with them reproduces the settings exactly (shortest round-trip doubles).
std::map<std::string, std::string> describe(const Settings& settings);

// One line of documentation per key ("Camera.fx: focal length ... (ORB-SLAM3: Camera1.fx)").
std::map<std::string, std::string> describe_keys();

// Throws stillslam::Error naming the settings file and the first key of `keys` (primary or
// ORB-SLAM3 name) that neither the file nor an override set, e.g. DepthMapFactor for RGB-D runs.
void require_keys(const Settings& settings, std::initializer_list<std::string_view> keys);

}  // namespace stillslam
