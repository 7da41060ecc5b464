#pragma once
// How frames reach the tracker. Two policies:
//  - SequentialFrameSource: every frame, in order, as fast as the tracker takes them (with the
//    dataset's background prefetch);
//  - PlaybackFrameSource: frames released at R x their recorded timestamps; a frame the tracker
//    was not ready for is replaced by the next one and counted as dropped, as with a live camera.
// Both hand out a frame whose images cannot be used as its BadFrame under BadFramePolicy::skip.
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "stillslam/io/frame_sequence.hpp"

namespace stillslam {

class FrameSource {
 public:
  FrameSource() = default;
  FrameSource(const FrameSource&) = delete;
  FrameSource& operator=(const FrameSource&) = delete;
  virtual ~FrameSource() = default;

  // The next frame, or nullopt at the end. Rethrows a loading error at the frame that failed.
  virtual std::optional<LoadedFrame> next() = 0;
  [[nodiscard]] virtual std::size_t dropped() const = 0;
};

struct FrameRange {
  std::size_t first = 0;
  std::size_t end = 0;  // one past the last frame
};

std::unique_ptr<FrameSource> make_sequential_source(const FrameSequence& sequence, FrameRange range,
                                                    std::size_t prefetch,
                                                    BadFramePolicy bad_frames);

std::unique_ptr<FrameSource> make_playback_source(const FrameSequence& sequence, FrameRange range,
                                                  double rate, BadFramePolicy bad_frames);

}  // namespace stillslam
