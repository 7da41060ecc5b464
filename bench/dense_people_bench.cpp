// How much of the people a run's dense map kept (issue 13, item 4): reads a `stillslam run
// --dense-map` folder (stats.json for the dataset and the exact settings, keyframes.txt,
// dense_map.bt, dense_map.ply) and the dataset's ground-truth masks (dynaug's masks.txt), and
// prints the share of the people's 3-D points (ground-truth moving pixels of each keyframe,
// back-projected with its estimated pose, see dense/people_in_map.hpp) that lie in an occupied
// OctoMap leaf and on the TSDF surface, and the share of the still scene's points (the other
// pixels) that found a surface point. A plain program: one JSON object on stdout.
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "stillslam/dense/keyframe_images.hpp"
#include "stillslam/dense/people_in_map.hpp"
#include "stillslam/dense/point_cloud_ply.hpp"
#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/system/run_dataset.hpp"
#include "stillslam/system/tracker_factory.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/json_file.hpp"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using namespace stillslam;
  CLI::App app{"dense_people_bench: the people's share of a run's dense map"};
  fs::path run;
  app.add_option("--run", run,
                 "output folder of `stillslam run --dense-map` on a sequence "
                 "with masks.txt")
      ->required()
      ->check(CLI::ExistingDirectory);
  CLI11_PARSE(app, argc, argv);
  try {
    const nlohmann::json stats = read_json_file(run / "stats.json");
    const fs::path dataset_dir = stats.at("run").at("dataset").get<std::string>();
    // The run's own settings, key by key (describe() round-trips through apply_overrides).
    Settings settings =
        load_settings(stats.at("run").at("settings_file").get<std::string>()).settings;
    std::vector<std::string> overrides;
    for (const auto& [key, value] : stats.at("settings").items()) {
      overrides.push_back(key + "=" + value.get<std::string>());
    }
    apply_overrides(settings, overrides);
    const auto dataset = open_run_dataset(dataset_dir, SensorKind::rgbd, settings);
    const std::optional<GroundTruthMasks> masks = GroundTruthMasks::find(dataset_dir);
    if (!masks) {
      throw Error(dataset_dir, "has no masks.txt: nothing to measure the people by");
    }
    const auto rig = make_camera_rig(settings, SensorKind::rgbd);
    const SurfaceCloud cloud = read_ply(run / "dense_map.ply");
    const OccupancyMap occupancy = OccupancyMap::read(run / "dense_map.bt");
    const SurfaceIndex surface(cloud, settings.dense.voxel_size);
    const PeopleInMap people = people_in_map(KeyframeImages(*dataset->frames, *rig),
                                             read_tum_trajectory(run / "keyframes.txt"), *masks,
                                             occupancy, surface, rig->camera, settings.dense);
    const nlohmann::json result{{"run", run.string()},
                                {"strategy", stats.at("settings").value("Dynamics.strategy", "")},
                                {"keyframes_with_masks", people.keyframes},
                                {"people_points", people.points},
                                {"in_occupied_leaf", people.in_occupied_leaf},
                                {"on_tsdf_surface", people.on_surface},
                                {"octomap_share", people.occupied_share()},
                                {"tsdf_share", people.surface_share()},
                                {"static_points", people.static_points},
                                {"static_on_tsdf_surface", people.static_on_surface},
                                {"static_tsdf_share", people.static_surface_share()}};
    std::cout << result.dump() << '\n';
  } catch (const std::exception& error) {
    std::cerr << "dense_people_bench: " << error.what() << '\n';
    return 1;
  }
  return 0;
}
