#pragma once
// Descriptor matching for ORB features: Hamming distance, brute force with Lowe's ratio test and
// a rotation-consistency check, and radius search around predicted pixels through the grid.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/features/orb_extractor.hpp"

namespace stillslam {

struct OrbMatcherSettings {
  // ORB-SLAM's distance thresholds out of 256 bits: TH_HIGH accepts a projection match (the
  // prediction already narrows the candidates), TH_LOW is for matches found by appearance alone.
  static constexpr int kThHigh = 100;
  static constexpr int kThLow = 50;

  int th_high = kThHigh;
  int th_low = kThLow;
  // Lowe's test: accept the best candidate only if best < ratio * second best.
  float nn_ratio = 0.75F;
  [[nodiscard]] OrbMatcherSettings with_nn_ratio(float ratio) const {
    OrbMatcherSettings copy = *this;
    copy.nn_ratio = ratio;
    return copy;
  }
  // Keep only matches whose keypoint angle difference falls in the dominant bins of a histogram:
  // one rigid image motion rotates all keypoints alike.
  bool check_orientation = true;
  int orientation_bins = 30;
  int orientation_kept_bins = 3;
  // A secondary bin is kept only with at least this fraction of the dominant bin's count.
  float orientation_min_bin_fraction = 0.1F;
};

// The nearest and second-nearest candidate of one query by descriptor distance, with the
// pyramid level (octave) of each: what the ratio tests of every matcher here look at.
struct BestTwo {
  int best_distance = std::numeric_limits<int>::max();
  int second_distance = std::numeric_limits<int>::max();
  int best_index = -1;  // none yet
  int best_level = -1;
  int second_level = -1;

  void offer(int distance, int index, int level = 0) {
    if (distance < best_distance) {
      second_distance = best_distance;
      second_level = best_level;
      best_distance = distance;
      best_index = index;
      best_level = level;
    } else if (distance < second_distance) {
      second_distance = distance;
      second_level = level;
    }
  }
  [[nodiscard]] bool passes_ratio(float ratio) const {
    return second_distance == std::numeric_limits<int>::max() ||
           static_cast<float>(best_distance) < ratio * static_cast<float>(second_distance);
  }
};

// Hamming distance of two 256-bit ORB descriptors (32 bytes each), four 64-bit popcounts.
[[nodiscard]] int hamming_distance(const std::uint8_t* a, const std::uint8_t* b);
[[nodiscard]] int hamming_distance(const cv::Mat& a, const cv::Mat& b);  // 1 x 32 CV_8U rows

// Histogram of keypoint rotations (angle in the second image minus angle in the first), to drop
// matches that disagree with the dominant rotation(s).
class RotationHistogram {
 public:
  explicit RotationHistogram(int bins = 30);
  void add(std::size_t match_index, float angle_from_degrees, float angle_to_degrees);
  // The match indices in the `kept_bins` fullest bins (secondary bins only when they hold at
  // least min_fraction of the fullest one's count), ascending.
  [[nodiscard]] std::vector<std::size_t> consistent(int kept_bins = 3,
                                                    float min_fraction = 0.1F) const;

 private:
  std::vector<std::vector<std::size_t>> bins_;
};

// For each query row, its nearest train row if distance <= max_distance and it passes the ratio
// test; each train row is used at most once (the closer query wins). DMatch: queryIdx, trainIdx,
// distance. No orientation check (descriptors carry no angle).
[[nodiscard]] std::vector<cv::DMatch> match_descriptors(const cv::Mat& query, const cv::Mat& train,
                                                        int max_distance, float nn_ratio);

// Brute force between two frames with distance <= th_low, the ratio test and (if enabled) the
// rotation-consistency check. Sorted by queryIdx.
[[nodiscard]] std::vector<cv::DMatch> match_brute_force(const OrbFeatures& query,
                                                        const OrbFeatures& train,
                                                        const OrbMatcherSettings& settings = {});

// A landmark predicted in the image: where (undistorted pixels), how far to look, which octaves
// its predicted scale allows, and its descriptor (1 x 32 CV_8U).
struct ProjectionQuery {
  cv::Mat descriptor;
  cv::Point2f pixel;
  float radius = 0.0F;
  int min_level = -1;  // negative: no bound
  int max_level = -1;
};

// For each query, the index of the frame feature it matches, or -1: the nearest descriptor among
// the grid's features within the radius and octave range, accepted if distance <= th_high and,
// when the two best candidates are on the same octave, best < ratio * second (ORB-SLAM's rule:
// across octaves the second best is a different-scale view, not an ambiguity). A feature matched
// by several queries keeps the closest one.
[[nodiscard]] std::vector<int> match_by_projection(const OrbFeatures& frame,
                                                   std::span<const ProjectionQuery> queries,
                                                   const OrbMatcherSettings& settings = {});

}  // namespace stillslam
