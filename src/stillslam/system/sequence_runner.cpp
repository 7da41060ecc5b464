#include "stillslam/system/sequence_runner.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "stillslam/eval/keypoint_errors.hpp"
#include "stillslam/report/keypoint_overlay.hpp"
#include "stillslam/system/frame_source.hpp"
#include "stillslam/util/atomic_file.hpp"
#include "stillslam/util/error.hpp"
#include "stillslam/util/stopwatch.hpp"

namespace stillslam {

RunOutput run_sequence(const FrameSequence& dataset, RgbdTracker& tracker,
                       const RunOptions& options, const ProgressCallback& progress) {
  if (options.first_frame >= dataset.size()) {
    throw Error(dataset.root(), fmt::format("the first frame {} is past the last frame ({} frames)",
                                            options.first_frame, dataset.size()));
  }
  const std::size_t available = dataset.size() - options.first_frame;
  const std::size_t count =
      options.max_frames ? std::min(*options.max_frames, available) : available;
  const FrameRange range{options.first_frame, options.first_frame + count};
  const std::size_t end = count;  // frames in the run, for the progress
  const auto source =
      options.playback_rate
          ? make_playback_source(dataset, range, *options.playback_rate, options.bad_frames)
          : make_sequential_source(dataset, range, options.prefetch_frames, options.bad_frames);

  for (FrameObserver* observer : options.observers) {
    observer->run_started(range);
  }
  RunOutput output;
  const Stopwatch wall;
  std::size_t handled = 0;
  while (!options.stop.stop_requested()) {
    Stopwatch stage;
    std::optional<LoadedFrame> loaded = source->next();
    if (!loaded) {
      break;
    }
    if (auto* bad = std::get_if<BadFrame>(&*loaded)) {
      spdlog::warn("frame {} (t = {:.6f} s) skipped: {}: {}", bad->index, bad->timestamp,
                   bad->file.string(), bad->problem);
      output.statistics.add_skipped(std::move(*bad));
      ++handled;
      if (progress) {
        progress(handled, end);
      }
      continue;
    }
    const RgbdFrame& frame = std::get<RgbdFrame>(*loaded);
    const double load_ms = stage.elapsed_ms();
    stage.restart();
    TrackingResult result = tracker.track(frame);
    const double track_ms = stage.elapsed_ms();

    FrameRecord record;
    record.index = frame.index;
    record.timestamp = frame.timestamp;
    record.state = result.state;
    record.is_keyframe = result.is_keyframe;
    record.features = result.features;
    record.inliers = result.inliers;
    record.lines = result.lines;
    record.stage_times.push_back({"load", load_ms});
    for (auto& stage_time : result.stage_times) {
      record.stage_times.push_back(std::move(stage_time));
    }
    record.stage_times.push_back({"track_total", track_ms});
    record.enhancement = result.enhancement;
    if (result.rejection) {
      record.rejected_keypoints = static_cast<int>(result.rejection->rejected.size());
      record.regions = result.rejection->regions;
      record.dynamic_frame = result.rejection->dynamic_frame;
      const cv::Mat mask = options.ground_truth_masks
                               ? options.ground_truth_masks->load(frame.timestamp)
                               : cv::Mat();
      if (!mask.empty()) {
        record.confusion =
            score_keypoints(mask, result.rejection->rejected, result.rejection->kept);
        record.errors =
            explain_keypoint_errors(mask, result.rejection->rejected, result.rejection->kept,
                                    {result.rejection->boxes, result.rejection->dynamic_mask});
      }
      if (!options.rejection_pictures.empty()) {
        // The moving mask and the boxes under the keypoints, as the viewer draws them.
        cv::Mat objects = frame.colour.clone();
        draw_dynamic_objects(objects, *result.rejection);
        write_png_atomically(options.rejection_pictures / fmt::format("{:06d}.png", frame.index),
                             draw_keypoint_rejection(objects, *result.rejection, mask));
      }
    }
    for (FrameObserver* observer : options.observers) {
      observer->frame_tracked(frame, result, record, tracker);
    }
    output.statistics.add(std::move(record));
    if (result.pose) {
      output.trajectory.push_back({frame.timestamp, *result.pose});
    }
    ++handled;
    if (progress) {
      progress(handled, end);
    }
  }
  output.statistics.set_interrupted(options.stop.stop_requested() && handled < end);
  tracker.shutdown();
  if (output.statistics.frames().empty() && !output.statistics.skipped().empty()) {
    const BadFrame& first = output.statistics.skipped().front();
    throw Error(dataset.root(), fmt::format("every one of the {} frames was skipped, the first "
                                            "for {}: {}",
                                            output.statistics.skipped().size(), first.file.string(),
                                            first.problem));
  }
  if (auto refined = tracker.refined_trajectory()) {
    output.trajectory = std::move(*refined);
  }
  output.keyframes = tracker.keyframe_trajectory();
  output.tracker_counters = tracker.counters();
  output.map = tracker.map_view();
  output.statistics.set_dropped_frames(source->dropped());
  output.statistics.set_wall_seconds(wall.elapsed_ms() / 1000.0);
  return output;
}

}  // namespace stillslam
