#include "dataset_settings.hpp"

#include <spdlog/spdlog.h>

#include "stillslam/util/error.hpp"

namespace stillslam::cli {
namespace {

std::filesystem::path resolve_settings_file(const std::filesystem::path& dataset,
                                            const std::filesystem::path& given) {
  if (!given.empty()) {
    return given;
  }
  const auto beside = dataset / "orbslam_settings.yaml";
  if (std::filesystem::exists(beside)) {
    return beside;
  }
  throw Error(dataset,
              "no settings file: the folder has no orbslam_settings.yaml; pass "
              "--settings FILE (an ORB-SLAM2/3 settings file)");
}

}  // namespace

DatasetSettings load_dataset_settings(const std::filesystem::path& dataset,
                                      const std::filesystem::path& given,
                                      const std::vector<std::string>& overrides,
                                      SensorKind sensor) {
  DatasetSettings result;
  result.file = resolve_settings_file(dataset, given);
  SettingsLoadResult loaded = load_settings(result.file);
  for (const auto& warning : loaded.warnings) {
    spdlog::warn("{}", warning);
  }
  result.settings = std::move(loaded.settings);
  // An RGB-D run without its depth factor would silently read depth at the wrong scale.
  if (sensor == SensorKind::rgbd) {
    require_keys(result.settings, {"DepthMapFactor"});
  }
  apply_overrides(result.settings, overrides);
  return result;
}

}  // namespace stillslam::cli
