#pragma once
// The loop-closing stage: a thin orchestrator over detection (bag of words + consistency),
// verification (RANSAC transform + guided matching) and correction (fusion, essential graph,
// global bundle adjustment, in step or in the background). One call per keyframe that local
// mapping finished.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

#include "stillslam/loop/background_global_adjustment.hpp"
#include "stillslam/loop/keyframe_database.hpp"
#include "stillslam/loop/loop_corrector.hpp"
#include "stillslam/loop/loop_detector.hpp"
#include "stillslam/loop/loop_settings.hpp"
#include "stillslam/loop/loop_verifier.hpp"
#include "stillslam/loop/map_merger.hpp"
#include "stillslam/map/map.hpp"

namespace stillslam {

struct LoopReport {
  std::size_t candidates = 0;
  bool closed = false;
  std::uint64_t loop_keyframe = 0;  // the candidate the loop closed with
  LoopCorrectionReport correction;
  // The candidate lay in another map of the atlas: the link merged the two (then `correction`
  // is the merge's).
  std::optional<MapMergeReport> merge;
};

class LoopCloser {
 public:
  // Candidates are looked for among the keyframes of every map in `atlas`; a link within the
  // keyframe's own map closes a loop, a link to another map merges the two.
  LoopCloser(Map& map, Atlas& atlas, KeyframeDatabase& database, LoopSettings settings);

  // Local mapping must not run concurrently (the system calls this from the mapping thread,
  // after the keyframe was mapped, as ORB-SLAM2 does by pausing local mapping).
  LoopReport process(KeyFrame& keyframe);
  // The end of a run (mapping stopped): waits for a background global BA and applies it.
  void finish();
  [[nodiscard]] int loops_closed() const { return loops_closed_; }  // merges not included
  [[nodiscard]] int maps_merged() const { return maps_merged_; }
  [[nodiscard]] int global_adjustments_applied() const { return global_adjustments_applied_; }

 private:
  Map& map_;
  Atlas& atlas_;
  KeyframeDatabase& database_;
  LoopSettings settings_;
  LoopDetector detector_;
  LoopVerifier verifier_;
  std::unique_ptr<BackgroundGlobalAdjustment> background_;  // real time only
  std::uint64_t last_loop_keyframe_ = 0;
  // Counted on the mapping thread, read by whoever asks for the system's counters meanwhile.
  std::atomic<int> loops_closed_{0};
  std::atomic<int> maps_merged_{0};
  std::atomic<int> global_adjustments_applied_{0};

  bool apply_background_result();
};

}  // namespace stillslam
