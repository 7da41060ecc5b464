#pragma once
// Whether the tracker's constant-velocity prediction is sound enough to draw blur kernels from.
// The velocity is the motion between the last two tracked frames, so it is only as good as
// their poses; a pose solved from far fewer inliers than the camera usually keeps is less
// precise, and a kernel drawn from a wrong velocity makes deconvolution ring: the frame then
// tracks worse, predicts a wronger velocity, and so on. Measured on bonn_crowd_f000-399
// blurred over 40 ms: where a person filled the view (frames 300-325) inliers fell to a third
// of their usual count and the predicted kernels grew to 20-31 px against 4-9 px of rendered
// blur; ATE 0.018 m without deblurring, 0.100 m with. So a kernel is drawn only while both
// frames the velocity comes from kept at least a share of the recent median inliers.
#include <cstddef>
#include <deque>
#include <optional>

#include "stillslam/enhance/enhance_settings.hpp"

namespace stillslam {

class MotionTrust {
 public:
  explicit MotionTrust(const MotionTrustSettings& settings);

  // After each frame is tracked: the inliers its pose kept, nullopt when it was not tracked
  // (or the tracker reports none, e.g. dense odometry: then the velocity is always trusted).
  void observe(std::optional<int> inliers);

  // Whether the velocity predicted from the last two observed frames may draw a kernel.
  [[nodiscard]] bool trusted() const;

 private:
  MotionTrustSettings settings_;
  std::deque<int> recent_;                   // inliers of the last tracked frames, oldest first
  std::deque<std::optional<int>> last_two_;  // the last two frames observed, oldest first
  bool reports_inliers_ = false;
};

}  // namespace stillslam
