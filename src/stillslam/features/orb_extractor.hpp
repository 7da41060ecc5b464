#pragma once
// ORB feature extraction as the SLAM core needs it: an 8-level pyramid, FAST corners per grid
// cell with a fallback threshold (fixed as in ORB-SLAM, or adaptive as in paper 000), quadtree
// thinning to each level's quota, intensity-centroid orientation, rotated BRIEF, keypoints in
// level-0 pixels, undistortion, and a bucket grid for radius search.
#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "stillslam/camera/pinhole_camera.hpp"
#include "stillslam/features/feature_grid.hpp"
#include "stillslam/features/orb_descriptor.hpp"
#include "stillslam/features/orb_settings.hpp"
#include "stillslam/features/scale_pyramid.hpp"

namespace stillslam {

class FastThresholdPolicy;

struct OrbFeatures {
  // Distorted (as-measured) level-0 pixels; octave = pyramid level, angle in degrees, size = the
  // patch at level 0 (31 * scale), response = FAST score at its level.
  std::vector<cv::KeyPoint> keypoints;
  // keypoints[i].pt with the lens distortion removed (a copy when the camera has none).
  std::vector<cv::Point2f> undistorted;
  cv::Mat descriptors;  // N x 32 CV_8U; row i describes keypoints[i]
  ScalePyramid pyramid;
  FeatureGrid grid;                    // over `undistorted`
  double global_fast_threshold = 0.0;  // T_g of eq 6 (adaptive mode), ini_th_fast otherwise

  [[nodiscard]] std::size_t size() const { return keypoints.size(); }
  [[nodiscard]] bool empty() const { return keypoints.empty(); }
  [[nodiscard]] const std::uint8_t* descriptor(std::size_t i) const {
    return descriptors.ptr<std::uint8_t>(static_cast<int>(i));
  }
};

// What an extraction computes from the image alone, kept for a second extraction of the same
// image with another mask (dynamic-feature rejection extracts again around the moving objects):
// the pyramid, its smoothed levels and each level's FAST corners with the threshold they were
// found at. The second extraction's result is the same as without the cache.
struct OrbImageCache {
  // The grey image the cache was filled from, held so that no other image can take its place
  // at the same address while the cache lives.
  cv::Mat image;
  std::vector<cv::Mat> levels;
  std::vector<cv::Mat> blurred;                       // empty until a level needed it
  std::vector<int> fast_threshold;                    // per level, -1 = no corners kept yet
  std::vector<std::vector<cv::KeyPoint>> fast_found;  // per level, before the mask
};

class OrbExtractor {
 public:
  // Throws stillslam::Error for invalid settings (see ScalePyramid, and non-positive FAST
  // thresholds, cell size or local window). Without a camera (or with zero distortion) the
  // undistorted points are the keypoints and the grid spans the image.
  explicit OrbExtractor(OrbExtractorSettings settings = {},
                        std::optional<PinholeCamera> camera = std::nullopt);

  // `grey`: CV_8UC1. `mask` (optional, CV_8UC1, same size): 0 where no keypoint may lie.
  // Levels are processed in parallel; the result does not depend on the scheduling.
  // `cache` (optional): filled on the first call for an image, reused on later ones with it.
  [[nodiscard]] OrbFeatures extract(const cv::Mat& grey, const cv::Mat& mask = {},
                                    OrbImageCache* cache = nullptr) const;

  [[nodiscard]] const OrbExtractorSettings& settings() const { return settings_; }
  [[nodiscard]] const ScalePyramid& pyramid() const { return pyramid_; }

 private:
  struct LevelFeatures {
    std::vector<cv::KeyPoint> keypoints;  // level-0 pixels
    cv::Mat descriptors;
  };
  [[nodiscard]] LevelFeatures extract_level(const cv::Mat& image, int level, const cv::Mat& mask,
                                            const FastThresholdPolicy& policy,
                                            OrbImageCache& cache) const;
  [[nodiscard]] std::vector<cv::KeyPoint> detect_level(const cv::Mat& image, int level,
                                                       const cv::Mat& mask,
                                                       const FastThresholdPolicy& policy,
                                                       OrbImageCache& cache) const;
  [[nodiscard]] ImageBounds undistorted_bounds(cv::Size image_size) const;
  [[nodiscard]] std::vector<cv::Point2f> undistort(
      const std::vector<cv::KeyPoint>& keypoints) const;

  OrbExtractorSettings settings_;
  std::optional<PinholeCamera> camera_;
  ScalePyramid pyramid_;
  std::vector<BriefTest> pattern_;
  IntensityCentroid centroid_;
};

}  // namespace stillslam
