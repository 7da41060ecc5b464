#pragma once
// Parameters of the line features of YPL-SLAM (paper 001, sections 3.4-3.5): extraction in the
// static part of the image, LBD matching with a ratio test, and the point/line weights of eqs
// 11-12. The paper names the methods (LSD + LBD, nearest neighbour with a ratio threshold, Huber
// kernels, lambda_p / lambda_l) but gives no numbers; every default below is ours, with the
// reason next to it.
#include <optional>
#include <string_view>

namespace stillslam {

enum class LineDetectorKind {
  lsd,  // the paper's LSD (line_descriptor::LSDDetector, a Gaussian pyramid of octaves)
  fld,  // ximgproc::FastLineDetector: one level, several times faster than LSD on this CPU
};

[[nodiscard]] inline std::optional<LineDetectorKind> line_detector_from_string(
    std::string_view name) {
  if (name == "lsd") {
    return LineDetectorKind::lsd;
  }
  if (name == "fld") {
    return LineDetectorKind::fld;
  }
  return std::nullopt;
}
[[nodiscard]] inline std::string_view to_string(LineDetectorKind kind) {
  return kind == LineDetectorKind::fld ? "fld" : "lsd";
}

struct LineExtractorSettings {
  LineDetectorKind detector = LineDetectorKind::lsd;  // the paper's detector
  // LSD pyramid: octaves and the reduction between them. Two octaves of ratio 2 catch the long,
  // blurred edges that level 0 breaks into pieces. The extractor refuses more than 2: the limit
  // came from OpenCV's BinaryDescriptor, which mislabelled keylines of a third octave; our LBD
  // (features/lbd_descriptor) has no such limit, but a third octave is not measured.
  int lsd_octaves = 2;
  int lsd_scale = 2;
  // Segments shorter than this (level-0 pixels) are dropped: short ones are mostly texture, and
  // their direction (hence the line they define) is poorly constrained. 5 % of 640 px.
  double min_length = 32.0;
  // The longest segments are kept up to this count (PL-SLAM-style systems keep 100-300).
  int max_lines = 150;
  // FastLineDetector: gradient (Canny) thresholds and the maximum distance of an edge pixel
  // from the fitted segment; OpenCV's defaults except the length, which min_length sets.
  double fld_distance_threshold = 1.41421356;
  double fld_canny_low = 50.0;
  double fld_canny_high = 50.0;
  int fld_canny_aperture = 3;
  bool fld_merge = false;
  // Dynamic mask (CV_8U, 255 = moving object): a segment is sampled every pixel; samples inside
  // the mask are cut away and the segment keeps its longest unmasked run (dropped if that is
  // shorter than min_length). A sample within this many pixels of the mask counts as inside:
  // detector masks follow the object's outline only roughly, and an edge along the outline is
  // the object's own silhouette, which moves with it.
  int mask_margin = 2;
};

struct LineMatcherSettings {
  // LBD descriptors are 256 bits like ORB's; a match further than this is not the same edge.
  int max_distance = 80;
  // Section 3.4: nearest neighbour accepted only if clearly better than the second (Lowe's
  // test, best < ratio * second best).
  float nn_ratio = 0.8F;
  // Geometric checks: the segments' (undirected) orientations differ by at most this many
  // degrees, and, projected onto the first segment's direction, they overlap by at least this
  // fraction of the shorter one. Between frames 1/30 s apart edges rotate by a few degrees.
  double max_angle_difference_deg = 10.0;
  double min_overlap = 0.3;
  // The midpoint of the second segment lies within this many pixels of the first segment's
  // (infinite) line; 0 disables. Frame-to-frame motion at 30 Hz moves edges by tens of pixels
  // at most.
  double max_line_distance = 40.0;
};

// How lambda_p and lambda_l are made from eq 11's image score (see point_line_weights.hpp).
enum class LineWeightRule {
  // lambda_p = 1 (points keep ORB-SLAM2's weights), lambda_l = min(1, mean M_p): lines count
  // more as the view gets more dynamic and richer in lines than in points. Our default.
  anchored,
  paper,  // eq 12 as printed
};

[[nodiscard]] inline std::optional<LineWeightRule> line_weight_rule_from_string(
    std::string_view name) {
  if (name == "anchored") {
    return LineWeightRule::anchored;
  }
  if (name == "paper") {
    return LineWeightRule::paper;
  }
  return std::nullopt;
}
[[nodiscard]] inline std::string_view to_string(LineWeightRule rule) {
  return rule == LineWeightRule::paper ? "paper" : "anchored";
}

// Weights of the point and line terms in the cost (eqs 9, 11, 12).
struct PointLineWeightSettings {
  LineWeightRule rule = LineWeightRule::anchored;
  double mu = 1.0;           // mu of eq 11: s_r = mu S_d / S_0
  double ratio_limit = 0.5;  // r of eq 12: above it lambda_p = 1.25 mean(r_r)
  // delta of eq 10 on a line's error, pixels: the norm of its two endpoint distances.
  double huber_delta_px = 2.0;
};

// Lines.* settings.
struct LineSettings {
  bool enabled = false;  // Lines.enabled: 0 = points only (ORB-SLAM2), 1 = points and lines
  LineExtractorSettings extractor;
  LineMatcherSettings matcher;
  PointLineWeightSettings weights;
};

}  // namespace stillslam
