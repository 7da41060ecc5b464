#pragma once
// When tracking turns the current frame into a keyframe (ORB-SLAM2's NeedNewKeyFrame, RGB-D).
#include <cstddef>
#include <cstdint>

#include "stillslam/map/frame.hpp"
#include "stillslam/tracking/tracking_settings.hpp"

namespace stillslam {

struct MapperStatus {
  bool accepts_keyframes = true;  // local mapping is idle
  std::size_t queued_keyframes = 0;
};

struct KeyframeContext {
  std::uint64_t last_keyframe_frame = 0;  // frame id of the last keyframe
  std::uint64_t last_relocalisation_frame = 0;
  std::size_t keyframes_in_map = 0;
  int reference_tracked_landmarks = 0;  // the reference keyframe's well-observed landmarks
  int inliers = 0;                      // of the local-map tracking of this frame
};

enum class KeyframeDecision { skip, insert, insert_after_interrupting_mapping };

KeyframeDecision decide_keyframe(const Frame& frame, const KeyframeContext& context,
                                 const MapperStatus& mapper,
                                 const KeyframePolicySettings& settings);

}  // namespace stillslam
