#include "stillslam/dynamics/mobility_threshold.hpp"

#include <algorithm>

namespace stillslam {

MobilityDecision decide_by_mobility(const std::vector<double>& mobility,
                                    const MobilitySettings& settings) {
  MobilityDecision decision;
  const auto points = static_cast<int>(mobility.size());
  // m_th = initial + k * step (not a running sum, which drifts by rounding).
  for (int k = 0;; ++k) {
    const double threshold = settings.initial_threshold + k * settings.step;
    if (threshold >= 1.0 - 1e-9 || settings.step <= 0.0) {
      decision.threshold = settings.step <= 0.0 ? settings.initial_threshold : 1.0;
      decision.abandoned = settings.step > 0.0;
      break;
    }
    const auto dynamic = static_cast<int>(
        std::count_if(mobility.begin(), mobility.end(), [&](double m) { return m > threshold; }));
    if (points - dynamic >= settings.min_static_points || dynamic == 0) {
      decision.threshold = threshold;
      break;
    }
  }
  decision.dynamic.resize(mobility.size());
  for (std::size_t i = 0; i < mobility.size(); ++i) {
    decision.dynamic[i] = !decision.abandoned && mobility[i] > decision.threshold;
  }
  decision.static_points =
      points - static_cast<int>(std::count(decision.dynamic.begin(), decision.dynamic.end(), true));
  return decision;
}

bool is_dynamic_frame(const std::vector<double>& mobility, const MobilitySettings& settings) {
  const auto dynamic = std::count_if(mobility.begin(), mobility.end(), [&](double m) {
    return m > settings.dynamic_frame_threshold;
  });
  return dynamic > 1;
}

}  // namespace stillslam
