// How much of the people a run's dense map kept (issue 13, item 4): reads a `stillslam run
// --dense-map` folder (stats.json for the dataset and the exact settings, keyframes.txt,
// dense_map.bt, dense_map.ply) and the dataset's ground-truth masks (dynaug's masks.txt), and
// prints the share of the people's 3-D points (ground-truth moving pixels of each keyframe,
// back-projected with its estimated pose, see dense/people_in_map.hpp) that lie in an occupied
// OctoMap leaf and on the TSDF surface, and the share of the still scene's points (the other
// pixels) that found a surface point. When the run wrote its fusion masks (Dense.writeMasks),
// also where the people's points that stayed came from, judged in each point's own keyframe
// (dense/people_in_map.hpp PeopleOrigins): a detector miss, the mask's rim, a part the mask left
// uncovered, or left out by that keyframe and put there by another (or touching a still
// surface). With --rebuild DIR it first fuses the run's keyframes again into DIR, with the run's
// settings plus --set overrides, from keyframes.txt and the tracking masks its dense_masks/
// hold (so dense settings are compared without tracking again: the same keyframes, poses and
// masks), and scores DIR. A plain program: one JSON object on stdout.
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "stillslam/dense/dense_map_builder.hpp"
#include "stillslam/dense/fusion_masks.hpp"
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
  fs::path rebuild;
  app.add_option("--rebuild", rebuild,
                 "fuse the run's keyframes again into this folder (needs the run's dense_masks/, "
                 "Dense.writeMasks=1) and score that map");
  bool ground_truth_too = false;
  app.add_flag("--ground-truth-masks", ground_truth_too,
               "in the rebuild, remove the ground-truth moving pixels too (each keyframe's "
               "tracking mask or'ed with masks.txt's): what stays then touches the still scene or "
               "was fused by no keyframe's person pixels, the floor of what masks can do");
  std::vector<std::string> rebuild_overrides;
  app.add_option("--set", rebuild_overrides, "Key=value for the rebuild (repeatable)");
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
    const Trajectory keyframes = read_tum_trajectory(run / "keyframes.txt");
    fs::path map = run;
    if (!rebuild.empty()) {
      apply_overrides(settings, rebuild_overrides);
      settings.dense.write_masks = true;
      std::vector<KeyframeRecord> records;
      for (const StampedPose& keyframe : keyframes) {
        const cv::Mat fusion = read_fusion_mask(run, keyframe.timestamp);
        if (fusion.empty()) {
          throw Error(fusion_mask_file(run, keyframe.timestamp),
                      "missing: --rebuild needs a run with Dense.writeMasks=1");
        }
        cv::Mat removed = (fusion & kInTrackingMask) != 0;
        if (ground_truth_too) {
          removed |= masks->load(keyframe.timestamp) != 0;
        }
        records.push_back({keyframe.timestamp, keyframe.pose, RunLengthMask::encode(removed)});
      }
      fs::create_directories(rebuild);
      write_dense_map_report(
          rebuild / "dense_map.json",
          build_dense_map(*dataset->frames, records, *rig, settings.dense, rebuild));
      map = rebuild;
    }
    const SurfaceCloud cloud = read_ply(map / "dense_map.ply");
    const OccupancyMap occupancy = OccupancyMap::read(map / "dense_map.bt");
    const SurfaceIndex surface(cloud, settings.dense.voxel_size);
    const PeopleInMap people =
        people_in_map(KeyframeImages(*dataset->frames, *rig), keyframes, *masks, occupancy, surface,
                      rig->camera, settings.dense, map);
    const auto origins = [](const PeopleOrigins& found) {
      return nlohmann::json{{"missed", found.missed},
                            {"rim", found.rim},
                            {"uncovered", found.uncovered},
                            {"left_out", found.left_out}};
    };
    const nlohmann::json result{{"run", run.string()},
                                {"map", map.string()},
                                {"strategy", stats.at("settings").value("Dynamics.strategy", "")},
                                {"keyframes_with_masks", people.keyframes},
                                {"people_points", people.points},
                                {"in_occupied_leaf", people.in_occupied_leaf},
                                {"on_tsdf_surface", people.on_surface},
                                {"octomap_share", people.occupied_share()},
                                {"tsdf_share", people.surface_share()},
                                {"static_points", people.static_points},
                                {"static_on_tsdf_surface", people.static_on_surface},
                                {"static_tsdf_share", people.static_surface_share()},
                                {"keyframes_with_fusion_masks", people.keyframes_with_fusion_masks},
                                {"octomap_origins", origins(people.occupied_origins)},
                                {"tsdf_origins", origins(people.surface_origins)}};
    std::cout << result.dump() << '\n';
  } catch (const std::exception& error) {
    std::cerr << "dense_people_bench: " << error.what() << '\n';
    return 1;
  }
  return 0;
}
