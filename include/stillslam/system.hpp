#pragma once
// stillslam as a library: RGB-D SLAM driven frame by frame by the caller (a live camera, another
// dataset reader) instead of `stillslam run`. The same settings files, overrides and vocabulary
// as the CLI, and the same system behind them, so a frame sequence fed here gives what the CLI
// gives on the same images.
//
//   stillslam::SystemOptions options;
//   options.deterministic = true;
//   stillslam::System slam("orbslam_settings.yaml", options);
//   for (...) {
//     const auto frame = slam.track_rgbd(colour, depth, timestamp);
//     if (frame.camera_to_world) { ... }
//   }
//   slam.shutdown();
//   slam.save_trajectory("trajectory.txt");
//
// One thread drives a System; without `deterministic` local mapping and loop closing run on a
// thread of its own, and the trajectories move under them until shutdown().
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "stillslam/geometry/stamped_pose.hpp"
#include "stillslam/interface/tracking_state.hpp"

namespace stillslam {

struct SystemOptions {
  // Local mapping and loop closing in step with tracking: two runs give identical results,
  // and track_rgbd() takes longer on keyframes. Off: they run on their own thread.
  bool deterministic = false;
  // The bag-of-words vocabulary. Empty: Loop.vocabulary from the settings, else
  // $STILLSLAM_VOCABULARY, else the vocabulary shipped with stillslam (System::shipped_vocabulary).
  std::filesystem::path vocabulary;
  // "Key=Value" settings overrides on top of the file, as `stillslam run --set`
  // (e.g. "Dynamics.strategy=none", "Loop.enabled=0").
  std::vector<std::string> overrides;
};

struct TrackedFrame {
  TrackingState state = TrackingState::not_initialised;
  std::optional<SE3> camera_to_world;  // T_world_camera, when the frame was tracked
  bool keyframe = false;               // the frame became a keyframe
  // Map landmarks (points and lines) its final pose solve kept (ORB-SLAM2's tracked map points).
  std::optional<int> inliers;
};

class System {
 public:
  // Loads an ORB-SLAM2/3 settings file (it must give DepthMapFactor), applies the overrides and
  // builds the system. Throws stillslam::Error naming the file or key for an unreadable or
  // invalid settings file, a bad override, a vocabulary that cannot be read, or detector model
  // files that are missing (Dynamics.strategy=none needs none).
  explicit System(const std::filesystem::path& settings_file, SystemOptions options = {});
  ~System();
  // A moved-from System may only be assigned to or destroyed.
  System(System&&) noexcept;
  System& operator=(System&&) noexcept;
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  // Tracks one frame. `colour_bgr`: 8-bit, 3 channels (1 or 4 also accepted) in the byte order
  // cv::imread gives, the settings' Camera.RGB applied as ORB-SLAM does. `depth`: registered to
  // the colour image, CV_16UC1 raw (metres = raw / DepthMapFactor; 0 and 65535 are no reading)
  // or CV_32FC1 metres (0, negative and non-finite are no reading). Both Camera.width x
  // Camera.height. Timestamps in seconds, strictly increasing. The images are copied.
  // Throws stillslam::Error for a wrong size or type, a timestamp that is not finite or does not
  // increase, and after shutdown(); the system is unchanged then.
  TrackedFrame track_rgbd(const cv::Mat& colour_bgr, const cv::Mat& depth, double timestamp);

  // Every tracked frame's pose (camera-to-world), lost frames left out, with the corrections of
  // bundle adjustment and loop closing applied: final after shutdown().
  [[nodiscard]] Trajectory trajectory() const;
  // The keyframes' poses (camera-to-world) in the map now.
  [[nodiscard]] Trajectory keyframe_trajectory() const;
  // trajectory() / keyframe_trajectory() as TUM files ("timestamp tx ty tz qx qy qz qw"),
  // written atomically. Throws stillslam::Error naming the file when it cannot be written.
  void save_trajectory(const std::filesystem::path& file) const;
  void save_keyframe_trajectory(const std::filesystem::path& file) const;

  // Finishes the keyframes still queued for mapping and stops the mapping thread. Idempotent;
  // the destructor calls it.
  void shutdown();

  // Keyframes, landmarks, loops closed so far: the tracker's counters, as in stats.json
  // ("keyframes", "landmarks", "loops_closed", ... for the SLAM tracker).
  [[nodiscard]] std::map<std::string, double> counters() const;

  // The vocabulary shipped with stillslam, as this build knows it.
  [[nodiscard]] static std::filesystem::path shipped_vocabulary();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stillslam
