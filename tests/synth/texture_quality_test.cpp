// Texture quality at full resolution: enough well-spread ORB keypoints for the SLAM core, and
// anti-aliased texture. Slower than the unit tests (640x480 and 1280x960 renders).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/synth/synthetic_sequence.hpp"
#include "synth_test_support.hpp"

namespace stillslam::synth {
namespace {

using fixtures::cached_sequence;

struct OrbCoverage {
  std::size_t keypoints = 0;
  int well_covered_cells = 0;  // of 16
};

OrbCoverage orb_coverage(const cv::Mat& colour) {
  cv::Mat grey;
  cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::KeyPoint> keypoints;
  cv::ORB::create(1000)->detect(grey, keypoints);
  std::array<int, 16> cells{};
  for (const cv::KeyPoint& keypoint : keypoints) {
    const int cx = std::min(3, static_cast<int>(keypoint.pt.x * 4 / colour.cols));
    const int cy = std::min(3, static_cast<int>(keypoint.pt.y * 4 / colour.rows));
    ++cells[static_cast<std::size_t>(cy * 4 + cx)];
  }
  OrbCoverage coverage;
  coverage.keypoints = keypoints.size();
  // A cell is well covered with at least a quarter of its even share (1000 / 16 / 4).
  coverage.well_covered_cells =
      static_cast<int>(std::count_if(cells.begin(), cells.end(), [](int n) { return n >= 15; }));
  return coverage;
}

TEST(SyntheticSequence, TextureGivesOrbEnoughWellSpreadKeypointsAtFullResolution) {
  for (const auto scenario :
       {SynthScenario::static_scene, SynthScenario::dynamic, SynthScenario::loop}) {
    SynthSettings settings;
    settings.scenario = scenario;
    const auto& sequence = cached_sequence(settings);
    for (std::size_t frame = 0; frame < sequence.size(); frame += 150) {
      const OrbCoverage coverage = orb_coverage(sequence.render(frame).colour);
      EXPECT_GE(coverage.keypoints, 800U) << to_string(scenario) << " frame " << frame;
      EXPECT_GE(coverage.well_covered_cells, 12) << to_string(scenario) << " frame " << frame;
    }
  }
}

double mean_grey_difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat grey_a;
  cv::Mat grey_b;
  cv::cvtColor(a, grey_a, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b, grey_b, cv::COLOR_BGR2GRAY);
  cv::Mat difference;
  cv::absdiff(grey_a, grey_b, difference);
  return cv::mean(difference)[0];
}

// Anti-aliasing: a 320x240 frame should look like a 4x-resolution render of the same view
// box-filtered down to 320x240 (a supersampled reference). Reading only the finest texture
// level instead (no filtering) aliases, and lands much farther from the reference.
TEST(SyntheticSequence, FilteredTextureIsCloserToASupersampledReferenceThanUnfiltered) {
  SynthSettings settings = fixtures::small_settings(SynthScenario::static_scene, 900, 1, 320, 240);
  const SyntheticSequence filtered(settings);
  settings.texture_filtering = false;
  const SyntheticSequence unfiltered(settings);
  const SyntheticSequence reference(settings.with_image_size(1280, 960));
  for (const std::size_t frame : {30U, 500U}) {
    cv::Mat downsampled;
    cv::resize(reference.render(frame).colour, downsampled, cv::Size(320, 240), 0, 0,
               cv::INTER_AREA);
    const double filtered_error = mean_grey_difference(filtered.render(frame).colour, downsampled);
    const double aliased_error = mean_grey_difference(unfiltered.render(frame).colour, downsampled);
    EXPECT_LT(filtered_error, 0.7 * aliased_error) << "frame " << frame;
  }
}

}  // namespace
}  // namespace stillslam::synth
