#pragma once
// Something that watches a run frame by frame (the viewer's snapshot publisher, the report's
// thumbnails). It lives here, below them, so the sequence runner can call it without knowing who
// listens.
#include "stillslam/interface/rgbd_tracker.hpp"
#include "stillslam/system/frame_source.hpp"
#include "stillslam/system/run_statistics.hpp"

namespace stillslam {

class FrameObserver {
 public:
  FrameObserver() = default;
  FrameObserver(const FrameObserver&) = delete;
  FrameObserver& operator=(const FrameObserver&) = delete;
  virtual ~FrameObserver() = default;

  // Before the first frame: the dataset's frames the run will read (some may be skipped or
  // dropped and never reach frame_tracked).
  virtual void run_started(const FrameRange& /*range*/) {}

  // On the tracking thread after each tracked frame, with what the run records of it: must
  // return quickly (copy what it needs, never wait for a reader).
  virtual void frame_tracked(const RgbdFrame& frame, const TrackingResult& result,
                             const FrameRecord& record, const RgbdTracker& tracker) = 0;
};

}  // namespace stillslam
