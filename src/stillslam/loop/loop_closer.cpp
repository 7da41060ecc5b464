#include "stillslam/loop/loop_closer.hpp"

namespace stillslam {

LoopCloser::LoopCloser(Map& map, Atlas& atlas, KeyframeDatabase& database, LoopSettings settings)
    : map_(map),
      atlas_(atlas),
      database_(database),
      settings_(std::move(settings)),
      detector_(settings_),
      verifier_(settings_) {
  if (settings_.enabled && settings_.global_bundle_adjustment && settings_.background_global_ba) {
    background_ = std::make_unique<BackgroundGlobalAdjustment>(map_, settings_.global_ba);
  }
}

bool LoopCloser::apply_background_result() {
  if (background_ == nullptr) {
    return false;
  }
  const std::optional<SolvedWholeMap> solved = background_->take_result();
  if (!solved) {
    return false;
  }
  const auto lock = map_.write_lock();
  apply_whole_map_solution(map_, solved->solution);
  map_.notify_big_change();
  ++global_adjustments_applied_;
  return true;
}

void LoopCloser::finish() {
  if (background_ != nullptr) {
    background_->wait_until_idle();
    apply_background_result();
  }
}

LoopReport LoopCloser::process(KeyFrame& keyframe) {
  LoopReport report;
  apply_background_result();
  if (!settings_.enabled || keyframe.is_bad() ||
      map_.keyframe_count() <= static_cast<std::size_t>(settings_.min_keyframes_between_loops) ||
      (loops_closed_ + maps_merged_ > 0 &&
       keyframe.id() < last_loop_keyframe_ +
                           static_cast<std::uint64_t>(settings_.min_keyframes_between_loops))) {
    return report;
  }
  std::optional<VerifiedLoop> loop;
  {
    const auto lock = map_.read_lock();
    keyframe.not_erase = true;
    const auto candidates = detector_.detect(keyframe, database_);
    report.candidates = candidates.size();
    for (KeyFrame* candidate : candidates) {
      candidate->not_erase = true;
    }
    if (!candidates.empty()) {
      loop = verifier_.verify(keyframe, candidates);
    }
    for (KeyFrame* candidate : candidates) {
      candidate->not_erase = false;
    }
    keyframe.not_erase = false;
  }
  if (!loop) {
    return report;
  }
  const bool links_maps = !atlas_.same_map(keyframe, *loop->candidate);
  if (links_maps) {
    report.merge = merge_maps(map_, atlas_, keyframe, *loop, settings_);
    report.correction = report.merge->correction;
  } else {
    report.correction = correct_loop(map_, keyframe, *loop, settings_);
  }
  if (settings_.global_bundle_adjustment) {
    if (background_ != nullptr) {
      background_->request();
    } else {
      const auto lock = map_.write_lock();
      adjust_whole_map(map_, settings_.global_ba);
      map_.notify_big_change();
      ++global_adjustments_applied_;
    }
  }
  report.closed = true;
  report.loop_keyframe = loop->candidate->id();
  last_loop_keyframe_ = keyframe.id();
  ++(links_maps ? maps_merged_ : loops_closed_);
  return report;
}

}  // namespace stillslam
