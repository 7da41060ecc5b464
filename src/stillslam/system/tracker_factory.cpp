#include "stillslam/system/tracker_factory.hpp"

#include <cmath>
#include <cstdlib>

#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/odometry/rgbd_odometry_tracker.hpp"
#include "stillslam/system/slam_system.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {

std::filesystem::path resolve_vocabulary_file(const Settings& settings,
                                              const std::filesystem::path& shipped_default) {
  if (!settings.run.vocabulary.empty()) {
    return settings.run.vocabulary;
  }
  if (const char* env = std::getenv("STILLSLAM_VOCABULARY"); env != nullptr && *env != '\0') {
    return env;
  }
  return shipped_default;
}

std::shared_ptr<const CameraRig> make_camera_rig(const Settings& settings, SensorKind sensor) {
  auto rig = std::make_shared<CameraRig>();
  rig->sensor = sensor;
  rig->camera = settings.camera.camera;
  rig->bf = settings.camera.bf;
  // ORB-SLAM2: a point is close when its depth is below ThDepth baselines.
  rig->close_depth = settings.camera.bf / settings.camera.camera.fx() * settings.depth.th_depth;
  rig->depth_map_factor = settings.depth.depth_map_factor;
  if (const DepthCameraSettings& d = settings.depth.depth_camera;
      d.enabled() && sensor == SensorKind::rgbd) {
    const auto& colour = settings.camera.camera;
    const Eigen::Vector3d rotation_vector(d.rx, d.ry, d.rz);
    rig->depth_camera = DepthCameraCalibration{
        PinholeCamera(d.fx, d.fy, d.cx, d.cy, colour.width(), colour.height()),
        SE3(so3_exp(rotation_vector), Eigen::Vector3d(d.tx, d.ty, d.tz))};
  }
  return rig;
}

DynamicRejectionSettings rejection_settings(const Settings& settings) {
  DynamicRejectionSettings rejection;
  rejection.detector = settings.detector;
  rejection.policy = settings.class_policy;
  rejection.masks = settings.masks;
  rejection.portrait = settings.portrait;
  // One models folder for every network (Semantics.modelsDir).
  rejection.portrait.segmenter.models_dir = settings.detector.models_dir;
  rejection.portrait.segmenter.verify_checksums = settings.detector.verify_checksums;
  rejection.dynamics = settings.dynamics;
  return rejection;
}

std::unique_ptr<RgbdTracker> make_tracker(const Settings& settings, bool deterministic,
                                          const std::filesystem::path& vocabulary_file,
                                          SensorKind sensor, const MapPersistence& persistence) {
  switch (settings.run.tracker) {
    case TrackerKind::rgbd_odometry:
      if (sensor != SensorKind::rgbd) {
        throw Error("--tracker rgbd-odometry needs depth images: it runs in rgbd mode only");
      }
      if (!persistence.load.empty() || !persistence.save.empty() || persistence.localize) {
        throw Error(
            "--tracker rgbd-odometry keeps no map: --load-map, --save-map and "
            "--localize need the slam tracker");
      }
      return std::make_unique<RgbdOdometryTracker>(
          settings.camera.camera, settings.rgbd_odometry,
          make_camera_rig(settings, SensorKind::rgbd)->depth_camera);
    case TrackerKind::slam: {
      SlamSettings slam;
      slam.orb = settings.orb;
      slam.deterministic = deterministic;
      slam.loop.enabled = settings.run.loop_closing;
      slam.mapping.final_global_ba = settings.run.final_bundle_adjustment;
      slam.rejection = rejection_settings(settings);
      if (sensor == SensorKind::rgbd) {
        // Every RGB-D frame has its depth image, whose layer is eq. 4's segmentation there:
        // the segmenter would never run (instance_masks.hpp).
        slam.rejection.portrait.use = PortraitMaskUse::off;
      }
      slam.enhance = settings.enhance;
      slam.persistence = persistence;
      slam.persistence.session_reloc_frames = settings.run.session_reloc_frames;
      // A keyframe at least once a second when mapping idles (ORB-SLAM2: max frames = fps).
      slam.tracking.keyframes.max_frames = static_cast<int>(std::lround(settings.camera.fps));
      slam.tracking.max_frame_gap_s = settings.run.max_frame_gap_s;
      slam.tracking.stereo = settings.stereo.matcher;
      slam.tracking.lines = settings.lines;
      // Eq 10's delta on the line terms of every bundle adjustment, as in the pose solve.
      for (BundleAdjustmentOptions* ba :
           {&slam.mapping.local_ba, &slam.mapping.final_ba, &slam.loop.global_ba}) {
        ba->line_huber_delta_px = settings.lines.weights.huber_delta_px;
      }
      slam.tracking.monocular_initializer = settings.monocular_initializer;
      if (sensor == SensorKind::monocular) {
        slam.tracking = with_monocular_defaults(std::move(slam.tracking));
        slam.mapping = with_monocular_defaults(std::move(slam.mapping));
        slam.loop = with_monocular_defaults(std::move(slam.loop));
      }
      slam.keep_keyframe_masks = settings.dense.enabled;
      auto vocabulary = std::make_shared<const Vocabulary>(Vocabulary::load(vocabulary_file));
      auto detector = make_detector_for(slam.rejection);
      return std::make_unique<SlamSystem>(make_camera_rig(settings, sensor), std::move(vocabulary),
                                          slam, std::move(detector));
    }
  }
  throw Error("unknown tracker");
}

}  // namespace stillslam
