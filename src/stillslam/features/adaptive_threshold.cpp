#include "stillslam/features/adaptive_threshold.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

namespace stillslam {

namespace {

double p_log_p(double p) {
  return p > 0.0 ? p * std::log(p) : 0.0;
}

}  // namespace

std::vector<double> grey_histogram(const cv::Mat& grey, const cv::Mat& mask) {
  CV_Assert(grey.type() == CV_8UC1);
  CV_Assert(mask.empty() || (mask.type() == CV_8UC1 && mask.size() == grey.size()));
  std::array<std::uint64_t, 256> counts{};
  for (int y = 0; y < grey.rows; ++y) {
    const auto* row = grey.ptr<std::uint8_t>(y);
    const auto* mask_row = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < grey.cols; ++x) {
      if (mask_row == nullptr || mask_row[x] != 0) {
        ++counts[row[x]];
      }
    }
  }
  return {counts.begin(), counts.end()};
}

std::vector<double> ksw_entropy_curve(std::span<const double> histogram) {
  const std::size_t levels = histogram.size();
  std::vector<double> curve(levels, std::numeric_limits<double>::quiet_NaN());
  const double total = std::accumulate(histogram.begin(), histogram.end(), 0.0);
  if (levels < 2 || !(total > 0.0)) {
    return curve;
  }
  // H(S1) = -Σ (p_i/P_t) ln(p_i/P_t) = ln P_t - (Σ_{i<=t} p_i ln p_i) / P_t (eq 3), and likewise
  // for S2 with 1 - P_t (eq 4); running sums make the whole curve O(L).
  double all_plogp = 0.0;
  for (const double count : histogram) {
    all_plogp += p_log_p(count / total);
  }
  double cumulative_count = 0.0;
  double p_t = 0.0;
  double lower_plogp = 0.0;
  for (std::size_t t = 0; t + 1 < levels; ++t) {
    cumulative_count += histogram[t];
    const double p = histogram[t] / total;
    p_t += p;
    lower_plogp += p_log_p(p);
    // Decide emptiness on the counts: P_t computed by summing probabilities can miss 1 by ulps.
    if (cumulative_count <= 0.0 || cumulative_count >= total) {
      continue;
    }
    const double upper = 1.0 - p_t;
    const double h1 = std::log(p_t) - lower_plogp / p_t;
    const double h2 = std::log(upper) - (all_plogp - lower_plogp) / upper;
    curve[t] = h1 + h2;  // eq 5
  }
  return curve;
}

KswExtremes ksw_entropy_extremes(std::span<const double> histogram) {
  const std::vector<double> curve = ksw_entropy_curve(histogram);
  KswExtremes result;
  for (std::size_t t = 0; t < curve.size(); ++t) {
    const double h = curve[t];
    if (std::isnan(h)) {
      continue;
    }
    if (!result.valid) {
      result = {true, static_cast<int>(t), static_cast<int>(t), h, h};
      continue;
    }
    // Strict comparisons: the first (lowest) level wins ties, e.g. the flat stretches of H(S)
    // over empty bins.
    if (h > result.h_max) {
      result.h_max = h;
      result.t_max = static_cast<int>(t);
    }
    if (h < result.h_min) {
      result.h_min = h;
      result.t_min = static_cast<int>(t);
    }
  }
  return result;
}

double global_threshold(const KswExtremes& extremes, double k, double fallback) {
  if (!extremes.valid) {
    return fallback;
  }
  return k * std::abs(extremes.t_max - extremes.t_min);  // eq 6
}

double local_contrast_threshold(const cv::Mat& region, int n_brightest, int m_darkest, double k) {
  CV_Assert(region.empty() || region.type() == CV_8UC1);
  const int pixels = static_cast<int>(region.total());
  if (pixels == 0 || n_brightest < 1 || m_darkest < 1) {
    return 0.0;
  }
  // A histogram finds the n largest / m smallest values in O(pixels + 256) without sorting.
  std::array<int, 256> counts{};
  std::uint64_t sum = 0;
  for (int y = 0; y < region.rows; ++y) {
    const auto* row = region.ptr<std::uint8_t>(y);
    for (int x = 0; x < region.cols; ++x) {
      ++counts[row[x]];
      sum += row[x];
    }
  }
  const double mean = static_cast<double>(sum) / pixels;
  if (mean <= 0.0) {
    return 0.0;
  }
  const int n = std::min(n_brightest, pixels);
  const int m = std::min(m_darkest, pixels);
  double bright_sum = 0.0;
  for (int value = 255, needed = n; value >= 0 && needed > 0; --value) {
    const int taken = std::min(counts[value], needed);
    bright_sum += static_cast<double>(taken) * value;
    needed -= taken;
  }
  double dark_sum = 0.0;
  for (int value = 0, needed = m; value < 256 && needed > 0; ++value) {
    const int taken = std::min(counts[value], needed);
    dark_sum += static_cast<double>(taken) * value;
    needed -= taken;
  }
  return k * (bright_sum / n - dark_sum / m) / mean;  // eq 7
}

FastThresholdPolicy::FastThresholdPolicy(const OrbExtractorSettings& settings, const cv::Mat& grey,
                                         const cv::Mat& mask)
    : mode_(settings.threshold_mode),
      adaptive_(settings.adaptive),
      ini_th_fast_(settings.ini_th_fast),
      min_th_fast_(settings.min_th_fast) {
  if (mode_ == FastThresholdMode::adaptive) {
    const std::vector<double> histogram = grey_histogram(grey, mask);
    global_ =
        global_threshold(ksw_entropy_extremes(histogram), adaptive_.global_scale, ini_th_fast_);
  } else {
    global_ = ini_th_fast_;
  }
}

CellFastThresholds FastThresholdPolicy::for_cell(const cv::Mat& level_image,
                                                 cv::Point centre) const {
  if (mode_ == FastThresholdMode::fixed) {
    return {ini_th_fast_, min_th_fast_};
  }
  const int half = adaptive_.local_window / 2;
  const cv::Rect window(centre.x - half, centre.y - half, adaptive_.local_window,
                        adaptive_.local_window);
  const cv::Mat region = level_image(window & cv::Rect(0, 0, level_image.cols, level_image.rows));
  const double ratio = local_contrast_threshold(region, adaptive_.local_brightest,
                                                adaptive_.local_darkest, adaptive_.local_scale);
  // T_l is relative to the intensity (the paper's FAST threshold is a fraction of I_p); the
  // region's mean grey stands in for I_p, which makes T_l Ī_N = k (bright mean - dark mean).
  const double local = ratio * cv::mean(region)[0];
  const double blended = (1.0 - adaptive_.local_weight) * global_ + adaptive_.local_weight * local;
  const int initial = std::clamp(static_cast<int>(std::lround(blended)), adaptive_.min_threshold,
                                 adaptive_.max_threshold);
  const double fallback_ratio =
      ini_th_fast_ > 0 ? static_cast<double>(min_th_fast_) / ini_th_fast_ : 1.0;
  const int fallback =
      std::min(initial, std::max(adaptive_.min_fallback_threshold,
                                 static_cast<int>(std::lround(initial * fallback_ratio))));
  return {initial, fallback};
}

}  // namespace stillslam
