#include "stillslam/io/frame_prefetcher.hpp"

#include <fmt/format.h>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

std::size_t checked_first(const FrameSequence& dataset, std::size_t first, std::size_t last) {
  if (first > last || last > dataset.size()) {
    throw Error(dataset.root(), fmt::format("frame range [{}, {}) is outside the {} frames of "
                                            "the dataset",
                                            first, last, dataset.size()));
  }
  return first;
}

}  // namespace

FramePrefetcher::FramePrefetcher(const FrameSequence& sequence, std::size_t first, std::size_t last,
                                 std::size_t prefetch, BadFramePolicy bad_frames)
    : loader_(
          [&sequence, bad_frames](std::size_t index) { return sequence.load(index, bad_frames); },
          checked_first(sequence, first, last), last, prefetch) {}

FramePrefetcher::FramePrefetcher(std::function<LoadedFrame(std::size_t)> load, std::size_t first,
                                 std::size_t last, std::size_t prefetch)
    : loader_(std::move(load), first, last, prefetch) {}

}  // namespace stillslam
