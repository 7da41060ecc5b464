#pragma once
// The lightweight substation vSLAM's adaptive mobility threshold (eq. 1) and dynamic-frame flag
// (eq. 3), over the mobility of each keypoint's mask (0 outside every mask).
#include <vector>

#include "stillslam/dynamics/dynamics_settings.hpp"

namespace stillslam {

struct MobilityDecision {
  double threshold = 0.0;     // the m_th that was settled on
  bool abandoned = false;     // m_th reached 1: dynamic filtering given up for this frame
  std::vector<bool> dynamic;  // eq. 1 per keypoint: m > m_th
  int static_points = 0;
};

// Eq. 1 with m_th raised from initial_threshold by step until at least min_static_points are
// static; at m_th >= 1 every point is static (abandoned).
[[nodiscard]] MobilityDecision decide_by_mobility(const std::vector<double>& mobility,
                                                  const MobilitySettings& settings);

// Eq. 3: the frame is dynamic when more than one of its N points (a share above 1/N) is dynamic
// under m_th = dynamic_frame_threshold.
[[nodiscard]] bool is_dynamic_frame(const std::vector<double>& mobility,
                                    const MobilitySettings& settings);

}  // namespace stillslam
