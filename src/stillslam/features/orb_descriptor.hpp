#pragma once
// Orientation and rotated-BRIEF description of ORB keypoints (Rublee et al., "ORB: an efficient
// alternative to SIFT or SURF", ICCV 2011): the intensity-centroid angle over a circular patch and
// 256 binary intensity tests, rotated by that angle, on the smoothed image.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

namespace stillslam {

inline constexpr int kOrbDescriptorBytes = 32;  // 256 tests
inline constexpr int kOrbPatchSize = 31;        // the keypoint's patch at its own level
inline constexpr int kOrbHalfPatch = 15;        // radius of the orientation patch
// Keypoints are detected at least this far from a level's border, so the orientation disc
// (radius 15) and the rotated tests (radius <= kBriefTestRadius) stay inside the image.
inline constexpr int kOrbEdgeThreshold = 19;
inline constexpr int kBriefTestRadius = 13;

struct BriefTest {
  cv::Point a;
  cv::Point b;
};

// The 256 test point pairs, sampled once from a fixed-seed isotropic Gaussian centred on the
// keypoint with sigma = patch/5 (BRIEF's "G II" sampling, which the ORB paper starts from), each
// point inside the disc of radius kBriefTestRadius so that every rotation keeps it in bounds. The
// generator is our own (mt19937 + Box-Muller), so the pattern is identical on every platform.
[[nodiscard]] std::vector<BriefTest> make_brief_pattern(std::uint32_t seed = 0x5EEDB0BU);

// Intensity-centroid orientation (ORB paper, section 3.2): the angle of the vector from the
// keypoint to the centroid of intensity over a disc of radius kOrbHalfPatch.
class IntensityCentroid {
 public:
  IntensityCentroid();
  // Degrees in [0, 360) in image coordinates (x right, y down); `centre` at least kOrbHalfPatch
  // pixels inside `image` (CV_8U).
  [[nodiscard]] float angle_degrees(const cv::Mat& image, cv::Point centre) const;
  // Half-width of the disc on row offset v (0..radius): u runs over [-umax[v], umax[v]].
  [[nodiscard]] std::span<const int> row_half_widths() const { return umax_; }

 private:
  std::vector<int> umax_;
};

// Writes the 32-byte descriptor of the keypoint at `centre` (level pixels) with orientation
// `angle_degrees`, testing I(a) < I(b) on `blurred` for every rotated pair. Bit i of the result
// (byte i / 8, bit i % 8) is test i.
void describe_orb(const cv::Mat& blurred, cv::Point centre, float angle_degrees,
                  std::span<const BriefTest> pattern, std::span<std::uint8_t> out);

}  // namespace stillslam
