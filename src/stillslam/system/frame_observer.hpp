#pragma once
// Something that watches a run frame by frame (the viewer's snapshot publisher). It lives here,
// below the viewer, so the sequence runner can call it without knowing who listens.
#include "stillslam/interface/rgbd_tracker.hpp"
#include "stillslam/system/run_statistics.hpp"

namespace stillslam {

class FrameObserver {
 public:
  FrameObserver() = default;
  FrameObserver(const FrameObserver&) = delete;
  FrameObserver& operator=(const FrameObserver&) = delete;
  virtual ~FrameObserver() = default;

  // On the tracking thread after each tracked frame, with what the run records of it: must
  // return quickly (copy what it needs, never wait for a reader).
  virtual void frame_tracked(const RgbdFrame& frame, const TrackingResult& result,
                             const FrameRecord& record, const RgbdTracker& tracker) = 0;
};

}  // namespace stillslam
