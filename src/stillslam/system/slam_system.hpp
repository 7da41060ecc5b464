#pragma once
// The RGB-D SLAM system: tracking, local mapping and loop closing composed by ownership.
// Real-time mode runs local mapping on its own thread, fed through a keyframe queue;
// deterministic mode runs it inline, in step with tracking, so a run reproduces bit for bit.
#include <filesystem>
#include <memory>

#include "stillslam/dynamics/dynamic_rejection.hpp"
#include "stillslam/enhance/enhance_settings.hpp"
#include "stillslam/interface/rgbd_tracker.hpp"
#include "stillslam/loop/keyframe_database.hpp"
#include "stillslam/loop/loop_settings.hpp"
#include "stillslam/loop/vocabulary.hpp"
#include "stillslam/map/map.hpp"
#include "stillslam/mapping/mapping_settings.hpp"
#include "stillslam/tracking/frame_builder.hpp"
#include "stillslam/tracking/tracking_settings.hpp"

namespace stillslam {

// Keeping the map between runs (persistence/): the file to start from, the file the final map
// goes to (after the final bundle adjustment), and ORB-SLAM2's localization mode.
struct MapPersistence {
  std::filesystem::path load;
  std::filesystem::path save;
  bool localize = false;  // needs `load`: track against it without changing it
  // Multi-session mapping (without `localize`): a session that has not relocalised into the
  // loaded map after this many frames starts a map of its own, merged into the loaded one when
  // place recognition links them (map/atlas.hpp, loop/map_merger.hpp); 0 = never (it keeps
  // trying to relocalise). RGB-D and stereo only (a monocular map's scale would need Sim(3)).
  int session_reloc_frames = 10;
};

struct SlamSettings {
  OrbExtractorSettings orb;
  TrackingSettings tracking;
  MappingSettings mapping;
  LoopSettings loop;
  DynamicRejectionSettings rejection;
  DeblurSettings enhance;
  MapPersistence persistence;
  bool deterministic = false;
  // Each keyframe keeps its frame's dynamic-object mask (run-length coded) for
  // keyframe_records(), e.g. for the dense map (Dense.enabled).
  bool keep_keyframe_masks = false;
};

class SlamSystem final : public RgbdTracker {
 public:
  // `detector` may be null only when settings.rejection's strategy is none. Throws
  // stillslam::Error naming the map file when settings.persistence.load cannot be used, and for
  // localize without a map to load.
  SlamSystem(std::shared_ptr<const CameraRig> rig, std::shared_ptr<const Vocabulary> vocabulary,
             SlamSettings settings, std::unique_ptr<FrameObjectDetector> detector = nullptr);
  ~SlamSystem() override;

  [[nodiscard]] std::string name() const override { return "slam"; }
  TrackingResult track(const RgbdFrame& frame) override;
  [[nodiscard]] Trajectory keyframe_trajectory() const override;
  [[nodiscard]] std::optional<Trajectory> refined_trajectory() const override;
  [[nodiscard]] std::vector<KeyframeRecord> keyframe_records() const override;
  void shutdown() override;
  [[nodiscard]] std::map<std::string, double> counters() const override;
  [[nodiscard]] std::optional<MapView> map_view() const override;

  [[nodiscard]] const Map& map() const;
  [[nodiscard]] int loops_closed() const;
  // Separate maps: 1, or more while a later session's map is not merged (multi-session).
  [[nodiscard]] std::size_t map_count() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stillslam
