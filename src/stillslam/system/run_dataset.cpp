#include "stillslam/system/run_dataset.hpp"

#include <spdlog/spdlog.h>

#include "stillslam/system/stereo_setup.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {

std::optional<SensorKind> sensor_from_string(std::string_view name) {
  if (name == "rgbd") {
    return SensorKind::rgbd;
  }
  if (name == "stereo") {
    return SensorKind::stereo;
  }
  if (name == "mono") {
    return SensorKind::monocular;
  }
  return std::nullopt;
}

std::string_view to_string(SensorKind sensor) {
  switch (sensor) {
    case SensorKind::stereo:
      return "stereo";
    case SensorKind::monocular:
      return "mono";
    case SensorKind::rgbd:
      break;
  }
  return "rgbd";
}

SensorKind sensor_of_folder(const std::filesystem::path& dataset) {
  std::error_code ignored;
  return std::filesystem::is_directory(dataset / "mav0", ignored) ||
                 std::filesystem::is_directory(dataset / "cam0", ignored)
             ? SensorKind::stereo
             : SensorKind::rgbd;
}

void require_folder_gives(const std::filesystem::path& folder, SensorKind sensor) {
  const SensorKind layout = sensor_of_folder(folder);
  if (sensor == SensorKind::stereo && layout != SensorKind::stereo) {
    throw Error(folder,
                "stereo mode reads EuRoC folders (mav0/cam0 and mav0/cam1); this "
                "folder has neither mav0/ nor cam0/");
  }
  if (sensor == SensorKind::rgbd && layout != SensorKind::rgbd) {
    throw Error(folder, "is a EuRoC folder: it has no depth images; run it with --mode stereo");
  }
}

RgbdImageExpectations rgbd_image_expectations(const Settings& settings) {
  return {settings.camera.camera.width(), settings.camera.camera.height(),
          settings.depth.depth_map_factor, settings.camera.colour_order_rgb};
}

std::unique_ptr<RunDataset> open_run_dataset(const std::filesystem::path& folder, SensorKind sensor,
                                             Settings& settings) {
  require_folder_gives(folder, sensor);
  auto opened = std::make_unique<RunDataset>();
  opened->sensor = sensor;
  // Monocular reads the folder as its layout says and keeps the colour (left) images only.
  if (sensor_of_folder(folder) == SensorKind::stereo && sensor != SensorKind::rgbd) {
    opened->euroc.emplace(EurocDataset::open(folder));
    const EurocDataset& euroc = *opened->euroc;
    if (euroc.unpaired_left() + euroc.unpaired_right() > 0) {
      spdlog::warn(
          "{}: {} cam0 and {} cam1 images have no partner with the same timestamp; "
          "they are left out",
          euroc.root().string(), euroc.unpaired_left(), euroc.unpaired_right());
    }
    opened->rectification.emplace(setup_stereo(settings, euroc));
    opened->frames = std::make_unique<EurocStereoSequence>(euroc, *opened->rectification);
    opened->ground_truth = euroc.ground_truth();
  } else {
    opened->tum.emplace(RgbdDataset::open_tum(folder, settings.run.association_max_difference));
    opened->frames =
        std::make_unique<TumFrameSequence>(*opened->tum, rgbd_image_expectations(settings));
    opened->ground_truth = opened->tum->ground_truth();
  }
  if (sensor == SensorKind::monocular) {
    opened->frames = std::make_unique<ColourOnlySequence>(std::move(opened->frames));
  }
  return opened;
}

}  // namespace stillslam
