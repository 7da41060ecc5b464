#include "stillslam/system/slam_system.hpp"

#include <spdlog/spdlog.h>
#include <opencv2/imgproc.hpp>

#include <mutex>

#include "stillslam/enhance/frame_enhancer.hpp"
#include "stillslam/enhance/motion_trust.hpp"
#include "stillslam/geometry/so3.hpp"
#include "stillslam/loop/loop_closer.hpp"
#include "stillslam/mapping/global_bundle_adjustment.hpp"
#include "stillslam/mapping/local_mapper.hpp"
#include "stillslam/persistence/map_file.hpp"
#include "stillslam/system/mapping_runner.hpp"
#include "stillslam/tracking/tracker.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/stopwatch.hpp"

namespace stillslam {

namespace {

// Deterministic mode detects inline; real-time mode on the detection thread.
std::unique_ptr<DetectionProvider> make_detection_provider(
    std::unique_ptr<FrameObjectDetector> detector, const SlamSettings& settings) {
  if (detector == nullptr) {
    return nullptr;
  }
  if (settings.deterministic) {
    return std::make_unique<InlineDetection>(std::move(detector));
  }
  return std::make_unique<ThreadedDetection>(std::move(detector),
                                             settings.rejection.detector.wait_budget_ms);
}

// What the run mode decides: real time runs the global BA after a loop on its own thread.
SlamSettings for_run_mode(SlamSettings settings) {
  settings.loop.background_global_ba = !settings.deterministic;
  return settings;
}

std::optional<DepthRegistration> make_depth_registration(const CameraRig& rig) {
  if (!rig.depth_camera) {
    return std::nullopt;
  }
  return DepthRegistration(*rig.depth_camera, rig.camera);
}

}  // namespace

class SlamSystem::Impl {
 public:
  Impl(std::shared_ptr<const CameraRig> rig, std::shared_ptr<const Vocabulary> vocabulary,
       SlamSettings settings, std::unique_ptr<FrameObjectDetector> detector)
      : settings_(for_run_mode(std::move(settings))),
        rig_(rig),
        vocabulary_(std::move(vocabulary)),
        database_(vocabulary_->word_count()),
        frame_builder_(rig, settings_.orb, settings_.tracking.depth, settings_.tracking.stereo,
                       settings_.tracking.lines),
        depth_registration_(make_depth_registration(*rig)),
        enhancer_(make_frame_enhancer(rig->camera, settings_.enhance)),
        motion_trust_(settings_.enhance.trust),
        rejection_(settings_.rejection, rig->camera,
                   make_detection_provider(std::move(detector), settings_)),
        mapper_(map_, database_, settings_.mapping),
        loop_closer_(map_, atlas_, database_, settings_.loop) {
    // Loop closing follows local mapping on the same thread, so mapping is paused while a
    // loop is corrected (ORB-SLAM2 stops local mapping for that).
    KeyframeMappedCallback close_loops = [this](KeyFrame& keyframe, const MappingReport&) {
      record_merge(keyframe, loop_closer_.process(keyframe));
    };
    if (settings_.deterministic) {
      auto inline_mapping = std::make_unique<InlineMapping>(mapper_, close_loops);
      inline_mapping_ = inline_mapping.get();
      sink_ = std::move(inline_mapping);
    } else {
      auto threaded = std::make_unique<ThreadedMapping>(mapper_, close_loops);
      threaded_mapping_ = threaded.get();
      sink_ = std::move(threaded);
    }
    tracker_ = std::make_unique<Tracker>(
        map_, database_, *vocabulary_, *sink_, settings_.tracking,
        make_map_initializer(rig->sensor, map_, *vocabulary_, settings_.tracking));
    const MapPersistence& persistence = settings_.persistence;
    if (persistence.localize && persistence.load.empty()) {
      throw Error("localization mode (--localize) needs a map to track against (--load-map FILE)");
    }
    if (!persistence.load.empty()) {
      load_map(persistence.load);
    }
    tracker_->set_localization_only(persistence.localize);
    if (!persistence.load.empty() && !persistence.localize &&
        persistence.session_reloc_frames > 0 && rig->has_depth()) {
      tracker_->start_new_maps(atlas_, persistence.session_reloc_frames);
    }
  }

  // A merge is rare and moves a whole map: a line in the log, and the first one in counters().
  void record_merge(const KeyFrame& keyframe, const LoopReport& report) {
    if (!report.merge) {
      return;
    }
    const MapMergeReport& merge = *report.merge;
    const Eigen::Vector3d t = merge.kept_from_absorbed.translation();
    const Eigen::Quaterniond q(merge.kept_from_absorbed.rotation());
    spdlog::info(
        "map {} merged into map {} at keyframe {} (t = {:.6f}) with keyframe {}: {} keyframes, "
        "{} points moved, {} fused; T_kept_absorbed t = [{:.6f} {:.6f} {:.6f}] q(xyzw) = "
        "[{:.6f} {:.6f} {:.6f} {:.6f}], absorbed map's origin t = {:.6f}",
        merge.absorbed, merge.kept, keyframe.id(), keyframe.timestamp(), report.loop_keyframe,
        merge.moved_keyframes, merge.moved_points, merge.correction.fused, t.x(), t.y(), t.z(),
        q.x(), q.y(), q.z(), q.w(), merge.absorbed_origin_timestamp);
    const std::lock_guard lock(first_merge_mutex_);
    if (!first_merge_) {
      first_merge_ = FirstMerge{keyframe.timestamp(), merge};
    }
  }

  // The whole file is decoded into new objects first (persistence/map_decoding.hpp); only then
  // do the keyframe database and the map take them over.
  void load_map(const std::filesystem::path& file) {
    Stopwatch clock;
    DecodedMap decoded = load_map_file(file, map_identity(*rig_, *vocabulary_), rig_, *vocabulary_);
    for (const auto& keyframe : decoded.contents.keyframes) {
      database_.add(keyframe.get());
    }
    loaded_keyframes_ = decoded.contents.keyframes.size();
    const auto lock = map_.write_lock();
    map_.adopt(std::move(decoded.contents));
    next_frame_id_ = decoded.next_frame_id;
    tracker_->start_in_loaded_map();
    map_load_ms_ = clock.elapsed_ms();
    spdlog::info("{}: loaded {} keyframes, {} points, {} lines in {:.1f} ms", file.string(),
                 map_.keyframe_count(), map_.point_count(), map_.line_count(), map_load_ms_);
  }

  TrackingResult track(const RgbdFrame& input) {
    TrackingResult result;
    Stopwatch clock;
    // Everything downstream (keypoint depth, depth masks) reads depth in the colour grid.
    RgbdFrame image = input;  // shares the pixels
    if (depth_registration_ && !input.depth.empty()) {
      image.depth = depth_registration_->register_to_colour(input.depth);
      result.stage_times.push_back({"registration", clock.elapsed_ms()});
      clock.restart();
    }
    enhance(image, result);
    clock.restart();
    // The detection thread (real-time mode) starts on the frame while its features are found.
    rejection_.submit(image);
    OrbImageCache orb_cache;  // the second extraction (around moving objects) reuses the first's
    OrbFeatures features = frame_builder_.extract(image, {}, &orb_cache);
    result.stage_times.push_back({"features", clock.elapsed_ms()});

    RejectionOutcome rejection = rejection_.process(
        image, std::move(features),
        [&](const cv::Mat& allowed) { return frame_builder_.extract(image, allowed, &orb_cache); },
        tracker_->predicted_pose());
    std::optional<LineCounts> line_counts;
    LineObservations lines;
    if (frame_builder_.extracts_lines()) {
      clock.restart();
      lines = frame_builder_.extract_lines(image, rejection.semantics.dynamic_mask);
      result.stage_times.push_back({"lines", clock.elapsed_ms()});
      line_counts = LineCounts{static_cast<int>(lines.size())};
    }
    Frame frame =
        frame_builder_.build(next_frame_id_++, image, std::move(rejection.kept), std::move(lines));
    result.features = static_cast<int>(frame.size());
    if (settings_.rejection.dynamics.strategy != DynamicStrategy::none) {
      result.stage_times.push_back({"detection", rejection.detection_ms});
      if (!settings_.deterministic && rejection.detections_own_frame) {
        // The network's time, on the frames whose own detections tracking used.
        result.stage_times.push_back({"detector", rejection.detector_ms});
      }
      result.stage_times.push_back({"dynamics", rejection.dynamics_ms});
      KeypointRejection report;
      report.rejected = std::move(rejection.dynamic_pixels);
      report.kept.reserve(frame.size());
      for (const cv::KeyPoint& keypoint : frame.features().keypoints) {
        report.kept.push_back(keypoint.pt);
      }
      report.regions = static_cast<int>(rejection.regions.size());
      report.dynamic_frame = rejection.semantics.dynamic_frame;
      for (const SemanticRegion& region : rejection.regions) {
        report.boxes.push_back(region.detection.box);
      }
      report.dynamic_mask = rejection.semantics.dynamic_mask;
      result.rejection = std::move(report);
    }
    frame.semantics = std::move(rejection.semantics);

    clock.restart();
    const TrackingOutcome outcome = tracker_->track(std::move(frame));
    rejection_.record_pose(image.timestamp, outcome.pose_cw);
    double tracking_ms = clock.elapsed_ms();
    if (inline_mapping_ != nullptr) {
      const double mapping_ms = inline_mapping_->take_elapsed_ms();
      tracking_ms -= mapping_ms;
      result.stage_times.push_back({"tracking", tracking_ms});
      result.stage_times.push_back({"mapping", mapping_ms});
    } else {
      result.stage_times.push_back({"tracking", tracking_ms});
    }
    result.state = outcome.state;
    result.inliers = outcome.inliers;
    motion_trust_.observe(outcome.pose_cw ? std::optional<int>(outcome.inliers) : std::nullopt);
    result.is_keyframe = outcome.new_keyframe != nullptr;
    if (result.is_keyframe && settings_.keep_keyframe_masks) {
      // Every moving region, whether or not the frame counts as dynamic (eq. 3): what the
      // dynamics stage would reject, drawn as dynamic_rejection draws it for re-extraction.
      keyframe_masks_[outcome.new_keyframe->id()] = RunLengthMask::encode(
          dynamic_region_mask(rejection.regions, rejection.classification.region_moving,
                              image.grey.size(), settings_.rejection.dynamics.mask_margin_px));
    }
    if (line_counts) {
      line_counts->matched = outcome.line_matches;
      line_counts->inliers = outcome.line_inliers;
      result.lines = line_counts;
    }
    if (outcome.pose_cw) {
      result.pose = outcome.pose_cw->inverse();
    }
    return result;
  }

  // Image enhancement, before the detector and the feature extractor see the frame: its blur
  // measured, and deblurred by the predicted camera motion when it needs it (enhance/). The
  // caller's images (drawn in --draw-dynamics pictures) stay as they were.
  void enhance(RgbdFrame& image, TrackingResult& result) const {
    Stopwatch clock;
    const DeblurOutcome outcome =
        enhancer_->enhance(image.colour, image.depth,
                           motion_trust_.trusted() ? tracker_->predicted_velocity() : std::nullopt);
    if (outcome.enhanced) {
      image.colour = outcome.image;
      cv::Mat grey;
      cv::cvtColor(image.colour, grey, cv::COLOR_BGR2GRAY);
      image.grey = grey;
    }
    result.enhancement =
        EnhancementReport{outcome.blur.value(), outcome.blur.horizontal, outcome.blur.vertical,
                          outcome.enhanced, outcome.longest_kernel_px};
    result.stage_times.push_back({"enhance", clock.elapsed_ms()});
  }

  void shutdown() {
    if (finished_) {
      return;
    }
    finished_ = true;
    if (threaded_mapping_ != nullptr) {
      threaded_mapping_->finish();
    }
    loop_closer_.finish();
    // Localization mode leaves the loaded map as it was.
    if (settings_.mapping.final_global_ba && !settings_.persistence.localize) {
      Stopwatch clock;
      const auto lock = map_.write_lock();
      final_ba_ = adjust_whole_map(map_, settings_.mapping.final_ba);
      final_ba_ms_ = clock.elapsed_ms();
    }
    if (!settings_.persistence.save.empty()) {
      if (atlas_.map_count() > 1) {
        spdlog::warn(
            "{}: {} maps were never merged; the file holds them all, each in its own frame",
            settings_.persistence.save.string(), atlas_.map_count());
      }
      const auto lock = map_.read_lock();
      save_map_file(settings_.persistence.save, map_, map_identity(*rig_, *vocabulary_),
                    next_frame_id_);
    }
  }

  Trajectory keyframe_trajectory() const {
    const auto lock = map_.read_lock();
    Trajectory trajectory;
    for (const KeyFrame* keyframe : map_.keyframes()) {
      trajectory.push_back({keyframe->timestamp(), keyframe->pose_inverse()});
    }
    return trajectory;
  }

  std::vector<KeyframeRecord> keyframe_records() const {
    const auto lock = map_.read_lock();
    std::vector<KeyframeRecord> records;
    for (const KeyFrame* keyframe : map_.keyframes()) {
      const auto mask = keyframe_masks_.find(keyframe->id());
      records.push_back({keyframe->timestamp(), keyframe->pose_inverse(),
                         mask == keyframe_masks_.end() ? RunLengthMask() : mask->second});
    }
    return records;
  }

  Trajectory refined_trajectory() const {
    const auto lock = map_.read_lock();
    Trajectory trajectory;
    for (const FramePoseRecord& record : tracker_->frame_records()) {
      if (record.lost || record.reference == nullptr) {
        continue;
      }
      // A culled reference keyframe hands its frames to its parent (ORB-SLAM2's trajectory).
      const KeyFrame* reference = record.reference;
      SE3 camera_from_reference = record.pose_relative_to_reference;
      while (reference->is_bad() && reference->parent() != nullptr) {
        camera_from_reference = camera_from_reference * reference->pose_relative_to_parent();
        reference = reference->parent();
      }
      const SE3 pose_cw = camera_from_reference * reference->pose();
      trajectory.push_back({record.timestamp, pose_cw.inverse()});
    }
    return trajectory;
  }

  const Map& map() const { return map_; }

  // Copied under the read lock: tracking and mapping wait only for the copy.
  MapView map_view() const {
    const auto lock = map_.read_lock();
    MapView view;
    const std::vector<MapPoint*> points = map_.points();
    view.landmarks.reserve(points.size());
    for (const MapPoint* point : points) {
      view.landmarks.push_back(point->position().cast<float>());
    }
    for (const KeyFrame* keyframe : map_.keyframes()) {
      view.keyframes.push_back({keyframe->id(), keyframe->timestamp(), keyframe->pose_inverse()});
      for (const auto& [other, weight] : keyframe->connections()) {
        if (other->id() > keyframe->id() && !other->is_bad()) {
          view.covisibility.push_back({keyframe->id(), other->id(), weight});
        }
      }
    }
    return view;
  }

  std::map<std::string, double> counters() const {
    const auto lock = map_.read_lock();
    std::map<std::string, double> totals{
        {"keyframes", static_cast<double>(map_.keyframe_count())},
        {"keyframes_created", static_cast<double>(map_.all_keyframes().size())},
        {"landmarks", static_cast<double>(map_.points().size())},
        {"line_landmarks", static_cast<double>(map_.lines().size())},
        {"loops_closed", static_cast<double>(loop_closer_.loops_closed())},
        {"relocalisations", static_cast<double>(tracker_->relocalisations())},
        {"global_adjustments", static_cast<double>(loop_closer_.global_adjustments_applied())}};
    if (!settings_.persistence.load.empty()) {
      totals["keyframes_loaded"] = static_cast<double>(loaded_keyframes_);
      totals["map_load_ms"] = map_load_ms_;
      totals["maps"] = static_cast<double>(atlas_.map_count());
      totals["maps_merged"] = static_cast<double>(loop_closer_.maps_merged());
      add_first_merge(totals);
    }
    if (final_ba_) {
      totals["final_ba_ms"] = final_ba_ms_;
      totals["final_ba_observations"] = static_cast<double>(final_ba_->observations);
      totals["final_ba_initial_cost"] = final_ba_->initial_cost;
      totals["final_ba_final_cost"] = final_ba_->final_cost;
    }
    return totals;
  }
  // When and how the first merge moved the later session's map: the keyframe that linked the
  // maps, the absorbed map's origin and T_kept_absorbed (translation, rotation vector), which
  // ground truth can check.
  void add_first_merge(std::map<std::string, double>& totals) const {
    const std::lock_guard lock(first_merge_mutex_);
    if (!first_merge_) {
      return;
    }
    const SE3& transform = first_merge_->report.kept_from_absorbed;
    const Eigen::Vector3d t = transform.translation();
    const Eigen::Vector3d r = so3_log(transform.rotation());
    totals["first_merge_timestamp"] = first_merge_->keyframe_timestamp;
    totals["first_merge_origin_timestamp"] = first_merge_->report.absorbed_origin_timestamp;
    for (int i = 0; i < 3; ++i) {
      const std::string axis(1, static_cast<char>('x' + i));
      totals["first_merge_translation_" + axis] = t[i];
      totals["first_merge_rotation_" + axis] = r[i];
    }
  }
  int loops_closed() const { return loop_closer_.loops_closed(); }
  std::size_t map_count() const { return atlas_.map_count(); }

 private:
  SlamSettings settings_;
  std::shared_ptr<const CameraRig> rig_;
  std::shared_ptr<const Vocabulary> vocabulary_;
  Map map_;
  Atlas atlas_;  // which map of a multi-session run each keyframe of map_ belongs to
  KeyframeDatabase database_;
  FrameBuilder frame_builder_;
  std::optional<DepthRegistration> depth_registration_;
  std::unique_ptr<FrameEnhancer> enhancer_;
  MotionTrust motion_trust_;  // whether the predicted velocity may draw deblurring kernels
  DynamicRejection rejection_;
  LocalMapper mapper_;
  LoopCloser loop_closer_;
  std::unique_ptr<KeyframeSink> sink_;
  InlineMapping* inline_mapping_ = nullptr;
  ThreadedMapping* threaded_mapping_ = nullptr;
  std::unique_ptr<Tracker> tracker_;
  std::uint64_t next_frame_id_ = 0;
  std::size_t loaded_keyframes_ = 0;
  double map_load_ms_ = 0.0;  // reading, checking and handing over the map file
  std::map<std::uint64_t, RunLengthMask> keyframe_masks_;  // by keyframe id (keep_keyframe_masks)
  bool finished_ = false;                                  // shutdown() ran
  std::optional<GlobalBundleAdjustmentReport> final_ba_;
  double final_ba_ms_ = 0.0;
  struct FirstMerge {
    double keyframe_timestamp = 0.0;
    MapMergeReport report;
  };
  mutable std::mutex first_merge_mutex_;  // set on the mapping thread, read by counters()
  std::optional<FirstMerge> first_merge_;
};

SlamSystem::SlamSystem(std::shared_ptr<const CameraRig> rig,
                       std::shared_ptr<const Vocabulary> vocabulary, SlamSettings settings,
                       std::unique_ptr<FrameObjectDetector> detector)
    : impl_(std::make_unique<Impl>(std::move(rig), std::move(vocabulary), std::move(settings),
                                   std::move(detector))) {}

SlamSystem::~SlamSystem() {
  try {
    impl_->shutdown();
  } catch (const std::exception& problem) {
    // Only when the run ended without calling shutdown(): a destructor must not throw.
    spdlog::error("shutting the SLAM system down: {}", problem.what());
  }
}

TrackingResult SlamSystem::track(const RgbdFrame& frame) {
  return impl_->track(frame);
}
Trajectory SlamSystem::keyframe_trajectory() const {
  return impl_->keyframe_trajectory();
}
std::optional<Trajectory> SlamSystem::refined_trajectory() const {
  return impl_->refined_trajectory();
}
std::vector<KeyframeRecord> SlamSystem::keyframe_records() const {
  return impl_->keyframe_records();
}
void SlamSystem::shutdown() {
  impl_->shutdown();
}
std::map<std::string, double> SlamSystem::counters() const {
  return impl_->counters();
}
std::optional<MapView> SlamSystem::map_view() const {
  return impl_->map_view();
}
const Map& SlamSystem::map() const {
  return impl_->map();
}
int SlamSystem::loops_closed() const {
  return impl_->loops_closed();
}
std::size_t SlamSystem::map_count() const {
  return impl_->map_count();
}

}  // namespace stillslam
