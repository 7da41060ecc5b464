#include "stillslam/loop/loop_closer.hpp"

namespace stillslam {

LoopCloser::LoopCloser(Map& map, KeyframeDatabase& database, LoopSettings settings)
    : map_(map),
      database_(database),
      settings_(std::move(settings)),
      detector_(settings_),
      verifier_(settings_) {}

LoopReport LoopCloser::process(KeyFrame& keyframe) {
  LoopReport report;
  if (!settings_.enabled || keyframe.is_bad() ||
      map_.keyframe_count() <= static_cast<std::size_t>(settings_.min_keyframes_between_loops) ||
      (loops_closed_ > 0 &&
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
  report.correction = correct_loop(map_, keyframe, *loop, settings_);
  report.closed = true;
  report.loop_keyframe = loop->candidate->id();
  last_loop_keyframe_ = keyframe.id();
  ++loops_closed_;
  return report;
}

}  // namespace stillslam
