#include "stillslam/io/frame_sequence.hpp"

#include <tuple>

#include <opencv2/imgproc.hpp>

#include "stillslam/io/image_validation.hpp"

namespace stillslam {

LoadedFrame EurocStereoSequence::load(std::size_t index, BadFramePolicy policy) const {
  StereoFrame pair;
  try {
    pair = dataset_.load(index);
  } catch (const ImageError& error) {
    if (policy == BadFramePolicy::fail) {
      throw;
    }
    const StereoFrameRecord& bad = dataset_.record(index);
    return BadFrame{bad.index, bad.timestamp, error.file(), error.problem()};
  }
  RgbdFrame frame;
  frame.index = pair.index;
  frame.timestamp = pair.timestamp;
  frame.colour_path = pair.left_path;
  frame.depth_path = pair.right_path;
  std::tie(frame.grey, frame.right) = rectification_.rectify(pair.left, pair.right);
  cv::cvtColor(frame.grey, frame.colour, cv::COLOR_GRAY2BGR);
  return frame;
}

LoadedFrame ColourOnlySequence::load(std::size_t index, BadFramePolicy policy) const {
  LoadedFrame loaded = inner_->load(index, policy);
  if (auto* frame = std::get_if<RgbdFrame>(&loaded)) {
    frame->depth = cv::Mat();
    frame->right = cv::Mat();
  }
  return loaded;
}

}  // namespace stillslam
