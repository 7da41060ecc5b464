#pragma once
// Builds the tracker a run asks for from its settings: the SLAM system (default) or the dense
// odometry baseline. Shared by the CLI and the sequence benchmark.
#include <filesystem>
#include <memory>

#include "stillslam/dynamics/dynamic_rejection.hpp"
#include "stillslam/interface/rgbd_tracker.hpp"
#include "stillslam/map/camera_rig.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/system/slam_system.hpp"

namespace stillslam {

// Loop.vocabulary, else $STILLSLAM_VOCABULARY, else `shipped_default`.
std::filesystem::path resolve_vocabulary_file(const Settings& settings,
                                              const std::filesystem::path& shipped_default);

// The rig of `sensor` from the settings' camera, Camera.bf and ThDepth (for stereo, the
// rectified camera and bf: see stereo_setup.hpp).
std::shared_ptr<const CameraRig> make_camera_rig(const Settings& settings, SensorKind sensor);

// The dynamic-feature rejection stage's settings (Semantics.*, Dynamics.*).
DynamicRejectionSettings rejection_settings(const Settings& settings);

// Throws Error for the dense odometry on a sensor other than RGB-D or with a map to load or
// save, and the map file's errors. A monocular SLAM tracker takes ORB-SLAM2's monocular
// tracking and mapping values (with_monocular_defaults).
std::unique_ptr<RgbdTracker> make_tracker(const Settings& settings, bool deterministic,
                                          const std::filesystem::path& vocabulary_file,
                                          SensorKind sensor = SensorKind::rgbd,
                                          const MapPersistence& persistence = {});

}  // namespace stillslam
