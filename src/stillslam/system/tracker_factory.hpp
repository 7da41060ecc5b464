#pragma once
// Builds the tracker a run asks for from its settings: the SLAM system (default) or the dense
// odometry baseline. Shared by the CLI and the sequence benchmark.
#include <filesystem>
#include <memory>

#include "stillslam/dynamics/dynamic_rejection.hpp"
#include "stillslam/interface/rgbd_tracker.hpp"
#include "stillslam/map/camera_rig.hpp"
#include "stillslam/settings/settings.hpp"

namespace stillslam {

// Loop.vocabulary, else $STILLSLAM_VOCABULARY, else `shipped_default`.
std::filesystem::path resolve_vocabulary_file(const Settings& settings,
                                              const std::filesystem::path& shipped_default);

std::shared_ptr<const CameraRig> make_rgbd_rig(const Settings& settings);

// The dynamic-feature rejection stage's settings (Semantics.*, Dynamics.*).
DynamicRejectionSettings rejection_settings(const Settings& settings);

std::unique_ptr<RgbdTracker> make_tracker(const Settings& settings, bool deterministic,
                                          const std::filesystem::path& vocabulary_file);

}  // namespace stillslam
