#pragma once
// A keyframe's images, read again from the dataset after the run by the keyframe's timestamp:
// a run keeps no images (a long run's keyframes would not fit in memory), only each keyframe's
// run-length coded dynamic mask. Depth comes registered to the colour camera when the rig says
// it must be, as tracking saw it.
#include <map>
#include <optional>

#include "stillslam/io/frame_sequence.hpp"
#include "stillslam/map/camera_rig.hpp"

namespace stillslam {

class KeyframeImages {
 public:
  // Both must outlive this.
  KeyframeImages(const FrameSequence& frames, const CameraRig& rig);

  // The frame taken at `timestamp` (within 1 µs); nullopt when the dataset has no such frame or
  // its images cannot be read (named in the log). Throws Error for a frame without depth.
  [[nodiscard]] std::optional<RgbdFrame> load(double timestamp) const;

 private:
  const FrameSequence& frames_;
  std::optional<DepthRegistration> registration_;
  std::map<double, std::size_t> index_by_time_;
};

}  // namespace stillslam
