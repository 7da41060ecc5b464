#pragma once
// The RGB-D SLAM system: tracking, local mapping and loop closing composed by ownership.
// Real-time mode runs local mapping on its own thread, fed through a keyframe queue;
// deterministic mode runs it inline, in step with tracking, so a run reproduces bit for bit.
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

struct SlamSettings {
  OrbExtractorSettings orb;
  TrackingSettings tracking;
  MappingSettings mapping;
  LoopSettings loop;
  DynamicRejectionSettings rejection;
  DeblurSettings enhance;
  bool deterministic = false;
};

class SlamSystem final : public RgbdTracker {
 public:
  // `detector` may be null only when settings.rejection's strategy is none.
  SlamSystem(std::shared_ptr<const CameraRig> rig, std::shared_ptr<const Vocabulary> vocabulary,
             SlamSettings settings, std::unique_ptr<ObjectDetector> detector = nullptr);
  ~SlamSystem() override;

  [[nodiscard]] std::string name() const override { return "slam"; }
  TrackingResult track(const RgbdFrame& frame) override;
  [[nodiscard]] Trajectory keyframe_trajectory() const override;
  [[nodiscard]] std::optional<Trajectory> refined_trajectory() const override;
  void shutdown() override;
  [[nodiscard]] std::map<std::string, double> counters() const override;
  [[nodiscard]] std::optional<MapView> map_view() const override;

  [[nodiscard]] const Map& map() const;
  [[nodiscard]] int loops_closed() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stillslam
