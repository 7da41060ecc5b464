#pragma once
// Blind refinement of a predicted motion blur from the blurred image itself (issue 12, item 2:
// "optionally refine the kernel blind"). A straight streak of length L along the unit direction
// d multiplies the image's spectrum by sinc(L w.d / 2), whose zeros repeat every 2 pi / L along
// d. In the power cepstrum, the inverse transform of log |G|^2, that periodic ripple is a
// negative peak at the offset L d (Cannon 1976; Rom 1975), while the scene's own, smooth log
// spectrum stays near the origin. The constant-velocity prediction only bounds the search: a
// hand-held camera's blur differs from it by a median 1-2 px and 15-28 degrees
// (bench/deblur_oracle), and with its kernels deblurring loses matches that the exposure's own
// motion wins back.
#include <optional>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stillslam/enhance/enhance_settings.hpp"

namespace stillslam {

struct CepstralStreak {
  Eigen::Vector2d extent;   // start-to-end offset of the streak, pixels (the sign is arbitrary)
  double dip_sigmas = 0.0;  // the dip below its ring's median, robust standard deviations
};

// The power cepstrum of `tile` (CV_32F, one channel), Hann-windowed, as a CV_32F image of the
// tile's size with the zero offset at (0, 0) (offsets wrap around).
[[nodiscard]] cv::Mat power_cepstrum(const cv::Mat& tile);

// The streak whose cepstral dip lies deepest in the wedge the prediction spans (directions
// within angle_window_deg of `predicted_extent`'s, lengths within the ratios of its length,
// both ways), or nothing when the deepest dip is not significant or the prediction is shorter
// than min_length_px.
[[nodiscard]] std::optional<CepstralStreak> find_cepstral_streak(
    const cv::Mat& tile, const Eigen::Vector2d& predicted_extent,
    const StreakSearchSettings& settings);

}  // namespace stillslam
