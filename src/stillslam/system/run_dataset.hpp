#pragma once
// The dataset of a run, opened for its sensor: a TUM-layout folder for RGB-D, a EuRoC folder
// for stereo (rectified as the settings say). What the folder is decides the sensor unless the
// caller names one.
#include <filesystem>
#include <memory>
#include <optional>
#include <string_view>

#include "stillslam/io/euroc_dataset.hpp"
#include "stillslam/io/frame_sequence.hpp"
#include "stillslam/io/rgbd_dataset.hpp"
#include "stillslam/map/camera_rig.hpp"
#include "stillslam/settings/settings.hpp"

namespace stillslam {

// "rgbd", "stereo", "mono"; nullopt for anything else.
std::optional<SensorKind> sensor_from_string(std::string_view name);
std::string_view to_string(SensorKind sensor);

// A EuRoC folder (mav0/ or cam0/ inside) is stereo, anything else RGB-D.
SensorKind sensor_of_folder(const std::filesystem::path& dataset);

struct RunDataset {
  SensorKind sensor = SensorKind::rgbd;
  std::optional<RgbdDataset> tum;
  std::optional<EurocDataset> euroc;
  std::optional<StereoRectification> rectification;  // stereo
  std::unique_ptr<FrameSequence> frames;             // reads from tum or euroc
  std::optional<Trajectory> ground_truth;            // of the (left) camera

  RunDataset() = default;
  RunDataset(const RunDataset&) = delete;
  RunDataset& operator=(const RunDataset&) = delete;
  RunDataset(RunDataset&&) = delete;  // frames refers to tum or euroc
};

// Throws Error naming `folder` when it cannot give `sensor`: stereo from a folder without
// mav0/cam0, RGB-D from a EuRoC folder. Monocular reads either (the colour or cam0 images).
void require_folder_gives(const std::filesystem::path& folder, SensorKind sensor);

// What every colour and depth image of a TUM-layout folder must be, from the settings: the
// camera's size, the depth factor and the colour order.
[[nodiscard]] RgbdImageExpectations rgbd_image_expectations(const Settings& settings);

// Opens `folder` for `sensor` (see require_folder_gives); for a EuRoC folder (stereo, or mono on
// rectified cam0) also sets the settings' camera and bf to the rectified pair's. A monocular
// run's frames carry no depth and no right image. Throws the readers' errors.
std::unique_ptr<RunDataset> open_run_dataset(const std::filesystem::path& folder, SensorKind sensor,
                                             Settings& settings);

}  // namespace stillslam
