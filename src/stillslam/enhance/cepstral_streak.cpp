#include "stillslam/enhance/cepstral_streak.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

namespace stillslam {
namespace {

// The cepstrum at a real-valued offset, bilinearly, offsets wrapping around.
double sample_wrapped(const cv::Mat& cepstrum, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x));
  const int y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0;
  const double fy = y - y0;
  const auto at = [&cepstrum](int col, int row) {
    const int r = ((row % cepstrum.rows) + cepstrum.rows) % cepstrum.rows;
    const int c = ((col % cepstrum.cols) + cepstrum.cols) % cepstrum.cols;
    return static_cast<double>(cepstrum.at<float>(r, c));
  };
  return (1 - fx) * (1 - fy) * at(x0, y0) + fx * (1 - fy) * at(x0 + 1, y0) +
         (1 - fx) * fy * at(x0, y0 + 1) + fx * fy * at(x0 + 1, y0 + 1);
}

// The angle between two directions of lines (modulo pi), radians in [0, pi/2].
double line_angle_between(double a, double b) {
  const double difference = std::fmod(std::abs(a - b), std::numbers::pi);
  return std::min(difference, std::numbers::pi - difference);
}

}  // namespace

cv::Mat power_cepstrum(const cv::Mat& tile) {
  if (tile.type() != CV_32F || tile.empty()) {
    throw std::invalid_argument("power_cepstrum: a non-empty CV_32F tile");
  }
  // Mean removed and Hann-windowed: the tile's edges would otherwise put a cross of energy on
  // the spectrum's axes that the log spreads over the cepstrum.
  cv::Mat window;
  cv::createHanningWindow(window, tile.size(), CV_32F);
  cv::Mat centred = tile - cv::mean(tile)[0];
  cv::Mat windowed;
  cv::multiply(centred, window, windowed);
  cv::Mat spectrum;
  cv::dft(windowed, spectrum, cv::DFT_COMPLEX_OUTPUT);
  cv::Mat planes[2];
  cv::split(spectrum, planes);
  cv::Mat power;
  cv::magnitude(planes[0], planes[1], power);
  cv::multiply(power, power, power);
  // A floor a millionth of the mean power: the log of an exact zero (a sinc zero on a grid
  // point) would dominate everything else.
  power += 1e-6 * cv::mean(power)[0] + 1e-12;
  cv::Mat log_power;
  cv::log(power, log_power);
  // log |G|^2 is real and even, so its transform is real: the real part of the complex one.
  cv::Mat transformed;
  cv::dft(log_power, transformed, cv::DFT_COMPLEX_OUTPUT | cv::DFT_SCALE);
  cv::split(transformed, planes);
  return planes[0];
}

std::optional<CepstralStreak> find_cepstral_streak(const cv::Mat& tile,
                                                   const Eigen::Vector2d& predicted_extent,
                                                   const StreakSearchSettings& settings) {
  const double predicted_length = predicted_extent.norm();
  if (predicted_length < settings.min_length_px) {
    return std::nullopt;
  }
  const double min_length =
      std::max(settings.min_length_px, settings.min_length_ratio * predicted_length);
  const double max_length =
      std::min({settings.max_length_px, settings.max_length_ratio * predicted_length,
                0.5 * std::min(tile.cols, tile.rows) - 2.0});
  if (max_length < min_length) {
    return std::nullopt;
  }
  const cv::Mat cepstrum = power_cepstrum(tile);
  const double predicted_angle = std::atan2(predicted_extent.y(), predicted_extent.x());
  const double window = settings.angle_window_deg * std::numbers::pi / 180.0;

  // Integer offsets of the annulus between the lengths, in rings of one pixel. The cepstrum is
  // even, so one half-plane (y > 0, or y == 0 and x > 0) holds every offset once. The scene's
  // own cepstrum falls off with the radius, so each offset is judged against its ring: its
  // depth below the ring's median in robust standard deviations (1.4826 x MAD) of the ring.
  const int reach = static_cast<int>(std::ceil(max_length));
  struct Offset {
    Eigen::Vector2i position;
    float value;
    bool in_wedge;
  };
  std::vector<std::vector<Offset>> rings(static_cast<std::size_t>(reach) + 1);
  for (int dy = 0; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      if (dy == 0 && dx <= 0) {
        continue;
      }
      const double radius = std::hypot(dx, dy);
      if (radius < min_length || radius > max_length) {
        continue;
      }
      const bool in_wedge = line_angle_between(std::atan2(dy, dx), predicted_angle) <= window;
      rings[static_cast<std::size_t>(std::lround(radius))].push_back(
          {{dx, dy}, cepstrum.at<float>(dy, (dx + cepstrum.cols) % cepstrum.cols), in_wedge});
    }
  }
  const auto median_of = [](std::vector<float> values) {
    const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
    std::nth_element(values.begin(), middle, values.end());
    return static_cast<double>(*middle);
  };
  CepstralStreak streak;
  streak.dip_sigmas = -std::numeric_limits<double>::infinity();
  Eigen::Vector2i deepest_offset = Eigen::Vector2i::Zero();
  for (const auto& ring : rings) {
    if (ring.size() < 8) {
      continue;  // too few offsets for a ring's statistics (the smallest radii)
    }
    std::vector<float> values;
    values.reserve(ring.size());
    for (const Offset& offset : ring) {
      values.push_back(offset.value);
    }
    const double median = median_of(values);
    for (float& value : values) {
      value = static_cast<float>(std::abs(value - median));
    }
    const double sigma = 1.4826 * median_of(values);
    if (!(sigma > 0.0)) {
      continue;
    }
    for (const Offset& offset : ring) {
      const double depth = (median - offset.value) / sigma;
      if (offset.in_wedge && depth > streak.dip_sigmas) {
        streak.dip_sigmas = depth;
        deepest_offset = offset.position;
      }
    }
  }
  if (streak.dip_sigmas < settings.min_dip_sigmas) {
    return std::nullopt;
  }
  // Sub-pixel length: a parabola through the cepstrum a pixel either side along the ray.
  const Eigen::Vector2d direction = deepest_offset.cast<double>().normalized();
  const double length = deepest_offset.cast<double>().norm();
  const auto along = [&](double r) {
    return sample_wrapped(cepstrum, r * direction.x(), r * direction.y());
  };
  const double before = along(length - 1.0);
  const double at = along(length);
  const double after = along(length + 1.0);
  const double curvature = before - 2.0 * at + after;
  double shift = curvature > 0.0 ? 0.5 * (before - after) / curvature : 0.0;
  shift = std::clamp(shift, -0.5, 0.5);
  streak.extent = (length + shift) * direction;
  return streak;
}

}  // namespace stillslam
