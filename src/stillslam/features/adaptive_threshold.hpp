#pragma once
// Adaptive FAST thresholds of paper 000 ("A Semantic SLAM Integrated with Enhanced YOLOv7 Target
// Detection Algorithm", section C): a global threshold from the KSW entropy of the grey histogram
// (eqs 1-6) and a local one from the contrast around each detection cell (eq 7).
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/features/orb_settings.hpp"

namespace stillslam {

// 256-bin histogram of a CV_8U image, counting only pixels where `mask` (CV_8U, optional) != 0.
[[nodiscard]] std::vector<double> grey_histogram(const cv::Mat& grey, const cv::Mat& mask = {});

// H(S) = H(S1) + H(S2) of eqs 3-5 for every split t (classes [0, t] and [t+1, L-1]); NaN where one
// class is empty (P_t = 0 or P_t = 1), where the entropies are undefined. Empty bins contribute
// 0 (the limit of p ln p). `histogram` holds counts or probabilities; it is normalised here.
[[nodiscard]] std::vector<double> ksw_entropy_curve(std::span<const double> histogram);

struct KswExtremes {
  bool valid = false;  // false when no split has both classes non-empty (< 2 occupied levels)
  int t_max = 0;       // level maximising H(S); ties go to the lowest level
  int t_min = 0;       // level minimising H(S) over the valid splits; ties to the lowest level
  double h_max = 0.0;
  double h_min = 0.0;
};
[[nodiscard]] KswExtremes ksw_entropy_extremes(std::span<const double> histogram);

// Eq 6: T_g = k |T_max - T_min|, in grey levels; `fallback` when the extremes are not valid
// (a constant image has no meaningful global threshold).
[[nodiscard]] double global_threshold(const KswExtremes& extremes, double k, double fallback);

// Eq 7 on a CV_8U region N: T_l = k (mean of the n largest - mean of the m smallest grey values)
// / mean grey of N. Dimensionless (a fraction of the intensity). 0 for an empty or all-black N;
// n and m are capped at the region's pixel count.
[[nodiscard]] double local_contrast_threshold(const cv::Mat& region, int n_brightest, int m_darkest,
                                              double k);

// The two FAST thresholds a detection cell tries: `initial`, then `fallback` if it found nothing.
struct CellFastThresholds {
  int initial = 20;
  int fallback = 7;
};

// Chooses each cell's thresholds. In fixed mode: ORB-SLAM's (ini_th_fast, min_th_fast). In
// adaptive mode: T_g from the frame's histogram once, then per cell the blend
// (1 - w) T_g + w T_l Ī_N, clamped to [min_threshold, max_threshold]; the fallback keeps fixed
// mode's ratio min_th_fast / ini_th_fast, floored at min_fallback_threshold.
class FastThresholdPolicy {
 public:
  // `grey`, `mask`: the level-0 frame and optional mask (masked pixels are left out of the
  // histogram, so a large dynamic region does not set the threshold of the rest).
  FastThresholdPolicy(const OrbExtractorSettings& settings, const cv::Mat& grey,
                      const cv::Mat& mask = {});

  [[nodiscard]] FastThresholdMode mode() const { return mode_; }
  [[nodiscard]] double global() const { return global_; }
  // `level_image` is the pyramid level, `centre` the cell centre in its pixels; the region N is
  // the L x L square around the centre, cut to the image.
  [[nodiscard]] CellFastThresholds for_cell(const cv::Mat& level_image, cv::Point centre) const;

 private:
  FastThresholdMode mode_;
  AdaptiveThresholdSettings adaptive_;
  int ini_th_fast_;
  int min_th_fast_;
  double global_ = 0.0;
};

}  // namespace stillslam
