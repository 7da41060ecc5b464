#pragma once
// ORB extractor parameters; ORB-SLAM's settings keys ORBextractor.* map onto the first five.
#include <optional>
#include <string_view>

namespace stillslam {

// How the FAST threshold of each grid cell is chosen.
enum class FastThresholdMode {
  fixed,     // ORB-SLAM: ini_th_fast everywhere, min_th_fast in cells where that finds nothing
  adaptive,  // paper 000 (enhanced-YOLOv7 SLAM), eqs 1-7: global KSW-entropy and local contrast
};

// "fixed" / "adaptive", for settings files and the command line; nullopt for anything else.
[[nodiscard]] inline std::optional<FastThresholdMode> fast_threshold_mode_from_string(
    std::string_view name) {
  if (name == "fixed") {
    return FastThresholdMode::fixed;
  }
  if (name == "adaptive") {
    return FastThresholdMode::adaptive;
  }
  return std::nullopt;
}
[[nodiscard]] inline std::string_view to_string(FastThresholdMode mode) {
  return mode == FastThresholdMode::adaptive ? "adaptive" : "fixed";
}

// Parameters of the adaptive FAST threshold (paper 000, section "ORB feature extraction based on
// adaptive thresholding"). The paper names k, L, n, m but gives no values; the defaults below are
// ours, chosen so that on ordinary indoor frames the threshold stays near ORB-SLAM's 20 in textured
// cells and drops well below it only where the local contrast is low.
struct AdaptiveThresholdSettings {
  // k of eq 6: T_g = k |T_max - T_min|, T_max/T_min the grey levels maximising/minimising the KSW
  // entropy H(S) (eqs 1-5). Indoor frames give |T_max - T_min| of roughly 100-200 levels.
  double global_scale = 0.12;
  // k of eq 7: T_l = k (mean of n brightest - mean of m darkest) / mean grey of the region N.
  // T_l is a fraction of the intensity, as the paper's FAST threshold is ("20 % of I_p"); it is
  // turned into grey levels by multiplying with the region's mean grey (our stand-in for I_p).
  double local_scale = 0.25;
  int local_window = 31;     // L: side of the square region N, in pixels of the pyramid level
  int local_brightest = 10;  // n: how many of the brightest pixels of N are averaged
  int local_darkest = 10;    // m: how many of the darkest pixels of N are averaged
  // The paper uses T_g where lighting is uniform and T_l "where lighting varies"; we blend the two
  // per cell: threshold = (1 - w) T_g + w T_l, w = local_weight (0: eq 6 only, 1: eq 7 only).
  double local_weight = 0.5;
  int min_threshold = 5;   // clamp of the cell's first threshold (FAST below ~5 fires on noise)
  int max_threshold = 50;  // clamp above: a huge threshold only ever empties a cell
  // The fallback threshold (for cells where the first one found nothing) is the cell's threshold
  // times min_th_fast / ini_th_fast, as in fixed mode, but never below this (3 finds ~15 % more
  // low-contrast corners than 4 on our frames but makes the one FAST pass per level ~30 % dearer).
  int min_fallback_threshold = 4;
};

struct OrbExtractorSettings {
  int n_features = 1000;      // ORBextractor.nFeatures
  double scale_factor = 1.2;  // ORBextractor.scaleFactor
  int n_levels = 8;           // ORBextractor.nLevels
  int ini_th_fast = 20;       // ORBextractor.iniThFAST
  int min_th_fast = 7;        // ORBextractor.minThFAST

  FastThresholdMode threshold_mode = FastThresholdMode::fixed;
  AdaptiveThresholdSettings adaptive;
  // Side of the FAST detection cells, in pixels of each level (ORB-SLAM's W = 30).
  int cell_size = 30;
};

}  // namespace stillslam
