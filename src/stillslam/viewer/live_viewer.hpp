#pragma once
// `run --viewer`: the snapshot board, the publisher the run calls after each frame, and the
// server that shows them, owned together. Constructed before the run, finished after it; the
// server stops when this is destroyed.
#include <optional>
#include <string>

#include "stillslam/geometry/stamped_pose.hpp"
#include "stillslam/system/sequence_runner.hpp"
#include "stillslam/viewer/live_content.hpp"
#include "stillslam/viewer/snapshot_publisher.hpp"
#include "stillslam/viewer/viewer_server.hpp"

namespace stillslam {

class LiveViewer {
 public:
  // `first_timestamp`: the run's first frame, whose camera is the map's world (the ground
  // truth is drawn from there). Throws Error when the server cannot start.
  LiveViewer(const ViewerSettings& settings, const ViewerAddress& address, std::string title,
             const std::optional<Trajectory>& ground_truth, double first_timestamp);

  [[nodiscard]] FrameObserver& observer() { return publisher_; }
  [[nodiscard]] std::string url() const { return server_.url(); }
  // The run is over: the final map (after the last bundle adjustment, as map.json has it) and
  // trajectory are published, and pages are told that nothing more will come.
  void finish(const RunOutput& output);
  [[nodiscard]] PublishingCost cost() const { return publisher_.cost(); }

 private:
  SnapshotBoard board_;
  SnapshotPublisher publisher_;
  LiveContent content_;
  ViewerServer server_;  // last: stops (in its destructor) before what it serves goes
};

}  // namespace stillslam
