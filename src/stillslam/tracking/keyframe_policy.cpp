#include "stillslam/tracking/keyframe_policy.hpp"

namespace stillslam {

KeyframeDecision decide_keyframe(const Frame& frame, const KeyframeContext& context,
                                 const MapperStatus& mapper,
                                 const KeyframePolicySettings& settings) {
  const auto max_frames = static_cast<std::uint64_t>(settings.max_frames);
  const auto min_frames = static_cast<std::uint64_t>(settings.min_frames);
  // Right after relocalisation the map is trusted less: wait before adding to it.
  if (frame.id() < context.last_relocalisation_frame + max_frames &&
      context.keyframes_in_map > max_frames) {
    return KeyframeDecision::skip;
  }
  int tracked_close = 0;
  int untracked_close = 0;
  if (frame.rig().has_depth()) {
    const auto& observations = frame.observations();
    for (std::size_t i = 0; i < frame.size(); ++i) {
      const float depth = observations.depth[i];
      if (depth > 0.0F && depth < frame.rig().close_depth) {
        if (frame.landmarks[i] != nullptr && !frame.outliers[i]) {
          ++tracked_close;
        } else {
          ++untracked_close;
        }
      }
    }
  }
  const bool need_close =
      tracked_close < settings.min_tracked_close && untracked_close > settings.min_untracked_close;
  const double ratio = context.keyframes_in_map < 2 ? 0.4 : settings.tracked_ratio;
  const double reference = context.reference_tracked_landmarks;

  const bool waited_max = frame.id() >= context.last_keyframe_frame + max_frames;
  const bool waited_min_and_idle =
      frame.id() >= context.last_keyframe_frame + min_frames && mapper.accepts_keyframes;
  const bool tracking_weak =
      frame.rig().has_depth() && (context.inliers < reference * 0.25 || need_close);
  const bool enough_new =
      (context.inliers < reference * ratio || need_close) && context.inliers > settings.min_inliers;
  if (!((waited_max || waited_min_and_idle || tracking_weak) && enough_new)) {
    return KeyframeDecision::skip;
  }
  if (mapper.accepts_keyframes) {
    return KeyframeDecision::insert;
  }
  // Mapping is busy: interrupt its bundle adjustment, and insert unless it is far behind.
  if (frame.rig().has_depth() && mapper.queued_keyframes < 3) {
    return KeyframeDecision::insert_after_interrupting_mapping;
  }
  return KeyframeDecision::skip;
}

}  // namespace stillslam
