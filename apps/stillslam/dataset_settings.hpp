#pragma once
// The settings of a command that reads a dataset: --settings FILE, else the dataset's own
// orbslam_settings.yaml, with --set overrides applied and warnings logged.
#include <filesystem>
#include <string>
#include <vector>

#include "stillslam/map/camera_rig.hpp"
#include "stillslam/settings/settings.hpp"

namespace stillslam::cli {

struct DatasetSettings {
  std::filesystem::path file;  // the settings file read
  Settings settings;
};

// Throws stillslam::Error naming the dataset when neither file exists, and (from the settings)
// for a bad file, a bad override or (RGB-D) a missing DepthMapFactor.
DatasetSettings load_dataset_settings(const std::filesystem::path& dataset,
                                      const std::filesystem::path& given,
                                      const std::vector<std::string>& overrides,
                                      SensorKind sensor = SensorKind::rgbd);

}  // namespace stillslam::cli
