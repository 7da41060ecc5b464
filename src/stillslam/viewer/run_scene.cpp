#include "stillslam/viewer/run_scene.hpp"

#include "stillslam/io/map_files.hpp"
#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/system/run_outputs.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/viewer/live_content.hpp"

namespace stillslam {

RunScene read_run_scene(const std::filesystem::path& run_dir, const Trajectory& trajectory) {
  const auto map_file = run_dir / MapFiles::json;
  if (!std::filesystem::exists(map_file)) {
    throw Error(map_file, "missing: the run was made before `run` wrote its map; run it again");
  }
  RunScene scene;
  scene.map = map_view_json(read_map_json(map_file));
  scene.map["trajectory"] = trajectory_positions_json(trajectory);
  const auto ground_truth_file = run_dir / RunFiles::ground_truth;
  scene.ground_truth = nlohmann::json::array();
  if (std::filesystem::exists(ground_truth_file) && !trajectory.empty()) {
    scene.ground_truth =
        ground_truth_positions_json(read_tum_trajectory(ground_truth_file),
                                    trajectory.front().timestamp, trajectory.front().pose);
  }
  return scene;
}

}  // namespace stillslam
