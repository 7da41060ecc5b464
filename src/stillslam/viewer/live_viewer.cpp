#include "stillslam/viewer/live_viewer.hpp"

namespace stillslam {

LiveViewer::LiveViewer(const ViewerSettings& settings, const ViewerAddress& address,
                       std::string title, const std::optional<Trajectory>& ground_truth,
                       double first_timestamp)
    : publisher_(board_, settings),
      content_(board_, settings, std::move(title),
               ground_truth ? ground_truth_positions_json(*ground_truth, first_timestamp, SE3())
                            : nlohmann::json::array()),
      server_(content_, address, settings) {}

void LiveViewer::finish(const RunOutput& output) {
  auto snapshot = std::make_shared<MapSnapshot>();
  snapshot->frame_index =
      output.statistics.frames().empty() ? 0 : output.statistics.frames().back().index;
  if (output.map) {
    snapshot->map = *output.map;
  }
  for (const StampedPose& pose : output.trajectory) {
    snapshot->trajectory.push_back(pose.pose.translation().cast<float>());
  }
  snapshot->counters = output.tracker_counters;
  board_.publish_map(std::move(snapshot));
  board_.finish();
}

}  // namespace stillslam
