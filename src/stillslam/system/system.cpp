// The public System (include/stillslam/system.hpp): the CLI's setup steps (settings, overrides,
// vocabulary, make_tracker) and the checks a dataset reader does on image files, applied to
// images that arrive in memory.
#include "stillslam/system.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>

#include "stillslam/io/image_validation.hpp"
#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/system/tracker_factory.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/source_tree.hpp"

namespace stillslam {
namespace {

constexpr const char* kTrack = "System::track_rgbd";

Settings load_system_settings(const std::filesystem::path& file,
                              const std::vector<std::string>& overrides) {
  SettingsLoadResult loaded = load_settings(file);
  for (const auto& warning : loaded.warnings) {
    spdlog::warn("{}", warning);
  }
  // Without its depth factor raw depth would be read at the wrong scale, silently.
  require_keys(loaded.settings, {"DepthMapFactor"});
  apply_overrides(loaded.settings, overrides);
  return std::move(loaded.settings);
}

void require_size(const cv::Mat& image, const char* what, const PinholeCamera& camera) {
  if (image.cols != camera.width() || image.rows != camera.height()) {
    throw Error(fmt::format("{}: {} image is {}x{}, expected {}x{} (Camera.width x Camera.height)",
                            kTrack, what, image.cols, image.rows, camera.width(), camera.height()));
  }
}

// The system may keep an image beyond this call (the epipolar test compares consecutive frames),
// and a camera loop typically reuses its buffers: never hold on to the caller's pixels.
cv::Mat owned(const cv::Mat& image, const cv::Mat& callers) {
  return image.data == callers.data ? image.clone() : image;
}

cv::Mat depth_in_metres(const cv::Mat& depth, double depth_map_factor) {
  if (depth.type() == CV_16UC1) {
    return depth_metres_from_raw(depth, depth_map_factor);
  }
  if (depth.type() != CV_32FC1) {
    throw Error(fmt::format(
        "{}: depth image must be CV_16UC1 (raw, / DepthMapFactor) or CV_32FC1 (metres), got {}",
        kTrack, image_type_name(depth)));
  }
  cv::Mat metres = depth.clone();
  metres.forEach<float>([](float& z, const int*) {
    if (!(std::isfinite(z) && z > 0.0F)) {
      z = 0.0F;  // what the frame builder reads as "no reading"
    }
  });
  return metres;
}

}  // namespace

class System::Impl {
 public:
  Impl(const std::filesystem::path& settings_file, SystemOptions options)
      : settings_(load_system_settings(settings_file, options.overrides)),
        tracker_(make_tracker(settings_, options.deterministic,
                              options.vocabulary.empty()
                                  ? resolve_vocabulary_file(settings_, shipped_vocabulary())
                                  : options.vocabulary)) {}

  TrackedFrame track(const cv::Mat& colour_bgr, const cv::Mat& depth, double timestamp) {
    if (shut_down_) {
      throw Error(fmt::format("{}: the system was shut down", kTrack));
    }
    if (!std::isfinite(timestamp)) {
      throw Error(fmt::format("{}: timestamp {} is not finite", kTrack, timestamp));
    }
    if (frames_ > 0 && !(timestamp > last_timestamp_)) {
      throw Error(fmt::format(
          "{}: timestamp {:.6f} s does not follow the previous frame's {:.6f} s (timestamps "
          "must increase)",
          kTrack, timestamp, last_timestamp_));
    }
    const PinholeCamera& camera = settings_.camera.camera;
    require_size(colour_bgr, "colour", camera);
    require_size(depth, "depth", camera);
    ColourImages colour = colour_images_from(colour_bgr, settings_.camera.colour_order_rgb, kTrack);
    RgbdFrame frame;
    frame.index = frames_;
    frame.timestamp = timestamp;
    frame.depth = depth_in_metres(depth, settings_.depth.depth_map_factor);
    frame.colour = owned(colour.bgr, colour_bgr);
    frame.grey = owned(colour.grey, colour_bgr);

    const TrackingResult result = tracker_->track(frame);
    ++frames_;
    last_timestamp_ = timestamp;
    if (result.pose) {
      tracked_.push_back({timestamp, *result.pose});
    }
    return {result.state, result.pose, result.is_keyframe, result.inliers};
  }

  Trajectory trajectory() const {
    // Trackers that refine poses after the fact say so; the others' poses are final as tracked.
    if (auto refined = tracker_->refined_trajectory()) {
      return std::move(*refined);
    }
    return tracked_;
  }
  Trajectory keyframe_trajectory() const { return tracker_->keyframe_trajectory(); }
  std::map<std::string, double> counters() const { return tracker_->counters(); }

  void shutdown() {
    tracker_->shutdown();
    shut_down_ = true;
  }

 private:
  Settings settings_;
  std::unique_ptr<RgbdTracker> tracker_;
  Trajectory tracked_;  // as track() returned them
  std::size_t frames_ = 0;
  double last_timestamp_ = 0.0;
  bool shut_down_ = false;
};

System::System(const std::filesystem::path& settings_file, SystemOptions options)
    : impl_(std::make_unique<Impl>(settings_file, std::move(options))) {}

System::~System() = default;
System::System(System&&) noexcept = default;
System& System::operator=(System&&) noexcept = default;

TrackedFrame System::track_rgbd(const cv::Mat& colour_bgr, const cv::Mat& depth, double timestamp) {
  return impl_->track(colour_bgr, depth, timestamp);
}

Trajectory System::trajectory() const {
  return impl_->trajectory();
}

Trajectory System::keyframe_trajectory() const {
  return impl_->keyframe_trajectory();
}

void System::save_trajectory(const std::filesystem::path& file) const {
  write_tum_trajectory(file, impl_->trajectory());
}

void System::save_keyframe_trajectory(const std::filesystem::path& file) const {
  write_tum_trajectory(file, impl_->keyframe_trajectory());
}

void System::shutdown() {
  impl_->shutdown();
}

std::map<std::string, double> System::counters() const {
  return impl_->counters();
}

std::filesystem::path System::shipped_vocabulary() {
  return source_tree_dir() / "vocabulary" / "stillslam_orb_k10_l5.voc";
}

}  // namespace stillslam
