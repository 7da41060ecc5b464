#pragma once
// Walks the frames [first, last) of a frame sequence in order, decoding up to `prefetch`
// frames ahead on a background thread (0 = decode inline when next() is called). A frame whose
// images cannot be used comes out as its BadFrame under BadFramePolicy::skip.
#include <cstddef>
#include <functional>
#include <optional>

#include "stillslam/io/background_loader.hpp"
#include "stillslam/io/frame_sequence.hpp"

namespace stillslam {

class FramePrefetcher {
 public:
  // `sequence` must outlive the prefetcher. Throws Error when [first, last) is not a range of
  // the sequence's frames.
  FramePrefetcher(const FrameSequence& sequence, std::size_t first, std::size_t last,
                  std::size_t prefetch, BadFramePolicy bad_frames);
  // Any frame source (tests, synthetic data): `load(i)` for i in [first, last).
  FramePrefetcher(std::function<LoadedFrame(std::size_t)> load, std::size_t first, std::size_t last,
                  std::size_t prefetch);

  // The next frame, or nullopt at the end. A frame that failed to load rethrows its Error here,
  // after all earlier frames were returned; the sequence ends with it.
  std::optional<LoadedFrame> next() { return loader_.next(); }

 private:
  BackgroundLoader<LoadedFrame> loader_;
};

}  // namespace stillslam
