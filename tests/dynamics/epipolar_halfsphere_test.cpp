// The epipolar test on real frames with two people (TUM fr3 walking_halfsphere, first 10
// colour frames, each judged against the frame two before it, the default frame gap):
// keypoints on the people should lie farther than ε from their epipolar lines, keypoints of the
// still room nearer. "On a person" is the central
// part of a detected person box (the box edges hold background); "room" is outside every box.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/dynamics/epipolar_check.hpp"
#include "stillslam/features/orb_extractor.hpp"
#include "stillslam/semantics/object_detector.hpp"
#include "stillslam/settings/settings.hpp"
#include "support/shared_data.hpp"

namespace stillslam {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> colour_frames(const fs::path& sequence) {
  std::ifstream list(sequence / "rgb.txt");
  std::vector<fs::path> frames;
  std::string line;
  while (std::getline(list, line)) {
    if (line.empty() || line[0] == '#') {
      continue;
    }
    frames.push_back(sequence / line.substr(line.find(' ') + 1));
  }
  return frames;
}

cv::Rect2f core_of(const cv::Rect2f& box) {
  return {box.x + 0.25F * box.width, box.y + 0.15F * box.height, 0.5F * box.width,
          0.7F * box.height};
}

TEST(EpipolarCheckOnWalkingHalfsphere, PeopleViolateTheConstraintAndTheRoomKeepsIt) {
  STILLSLAM_REQUIRE_SHARED(sequence,
                           "data/tum/rgbd_dataset_freiburg3_walking_halfsphere_10rgb_only");
  STILLSLAM_REQUIRE_SHARED(models, "models/yolox_nano");
  const Settings settings = load_settings(sequence / "orbslam_settings.yaml").settings;
  const auto detector =
      make_detector(DetectorSettings{.models_dir = test::shared_dir() / "models"});
  const OrbExtractor extractor(settings.orb, settings.camera.camera);
  EpipolarCheckSettings check_settings;
  EpipolarCheck check(check_settings, settings.camera.camera);

  int person_points = 0;
  int person_above = 0;
  int room_points = 0;
  int room_below = 0;
  int pairs_with_f = 0;
  for (const fs::path& file : colour_frames(sequence)) {
    const cv::Mat colour = cv::imread(file.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(colour.empty()) << file;
    cv::Mat grey;
    cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::Rect2f> people;
    for (const Detection& detection : detector->detect(colour)) {
      if (detection.class_name == "person") {
        people.push_back(detection.box);
      }
    }
    const OrbFeatures features = extractor.extract(grey);
    std::vector<bool> reference(features.size(), true);
    std::vector<bool> judged(features.size(), true);
    for (std::size_t i = 0; i < features.size(); ++i) {
      for (const cv::Rect2f& box : people) {
        if (box.contains(features.keypoints[i].pt)) {
          reference[i] = false;
        }
      }
    }
    const EpipolarEvidence evidence = check.measure(grey, features, reference, judged);
    if (!evidence.fundamental) {
      continue;
    }
    ++pairs_with_f;
    for (std::size_t i = 0; i < features.size(); ++i) {
      if (!evidence.measured(i)) {
        continue;
      }
      const bool above = evidence.distance[i] > check_settings.threshold_px;
      bool on_person = false;
      for (const cv::Rect2f& box : people) {
        on_person = on_person || core_of(box).contains(features.keypoints[i].pt);
      }
      if (on_person) {
        ++person_points;
        person_above += above ? 1 : 0;
      } else if (reference[i]) {
        ++room_points;
        room_below += above ? 0 : 1;
      }
    }
  }
  const double person_rate = person_points > 0 ? double(person_above) / person_points : 0.0;
  const double room_rate = room_points > 0 ? double(room_below) / room_points : 0.0;
  std::cout << "[ confusion ] " << pairs_with_f
            << " frame pairs with F; person cores: " << person_above << " of " << person_points
            << " above eps (" << person_rate << "); room: " << room_below << " of " << room_points
            << " below eps (" << room_rate << ")\n";
  EXPECT_GE(pairs_with_f, 8);
  EXPECT_GE(person_points, 100);
  // Measured 0.77 and 0.93 (consecutive frames: 0.57 and 0.97).
  EXPECT_GT(person_rate, 0.75);
  EXPECT_GT(room_rate, 0.9);
}

// The sequence's frames as the test sees them: grey images and their ORB features.
struct GreyFrame {
  cv::Mat grey;
  OrbFeatures features;
};

std::vector<GreyFrame> grey_frames(const fs::path& sequence, const Settings& settings) {
  const OrbExtractor extractor(settings.orb, settings.camera.camera);
  std::vector<GreyFrame> frames;
  for (const fs::path& file : colour_frames(sequence)) {
    GreyFrame frame;
    cv::cvtColor(cv::imread(file.string(), cv::IMREAD_COLOR), frame.grey, cv::COLOR_BGR2GRAY);
    frame.features = extractor.extract(frame.grey);
    frames.push_back(std::move(frame));
  }
  return frames;
}

// Distances equal bit for bit, NaN (not measured) where the other is NaN.
void expect_same_distances(const EpipolarEvidence& a, const EpipolarEvidence& b,
                           const std::vector<bool>& asked, std::size_t frame) {
  ASSERT_EQ(a.distance.size(), b.distance.size());
  for (std::size_t i = 0; i < a.distance.size(); ++i) {
    if (!asked[i]) {
      continue;
    }
    EXPECT_EQ(a.measured(i), b.measured(i)) << "frame " << frame << " keypoint " << i;
    if (a.measured(i) && b.measured(i)) {
      EXPECT_EQ(a.distance[i], b.distance[i]) << "frame " << frame << " keypoint " << i;
    }
  }
}

// The test builds an image's flow pyramid only when a test needs it: a frame that asked about
// no point still serves as the earlier image frame_gap frames later, with the same answers as
// when every frame asked.
TEST(EpipolarCheckOnWalkingHalfsphere, AFrameThatAskedNothingIsStillTheEarlierImage) {
  STILLSLAM_REQUIRE_SHARED(sequence,
                           "data/tum/rgbd_dataset_freiburg3_walking_halfsphere_10rgb_only");
  const Settings settings = load_settings(sequence / "orbslam_settings.yaml").settings;
  const std::vector<GreyFrame> frames = grey_frames(sequence, settings);
  ASSERT_GE(frames.size(), 9U);
  EpipolarCheck every_frame({}, settings.camera.camera);
  EpipolarCheck every_third({}, settings.camera.camera);
  int compared = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const std::size_t n = frames[k].features.size();
    const std::vector<bool> all(n, true);
    const std::vector<bool> none(n, false);
    const EpipolarEvidence full = every_frame.measure(frames[k].grey, frames[k].features, all, all);
    // Frames 2, 5, 8 ask, each against a frame (0, 3, 6) that asked nothing.
    const bool asks = k % 3 == 2;
    const EpipolarEvidence sparse =
        every_third.measure(frames[k].grey, frames[k].features, all, asks ? all : none);
    if (asks) {
      ASSERT_TRUE(full.fundamental.has_value()) << k;
      EXPECT_EQ(sparse.reference_pairs, full.reference_pairs) << k;
      expect_same_distances(full, sparse, all, k);
      compared += static_cast<int>(std::count_if(sparse.distance.begin(), sparse.distance.end(),
                                                 [](double d) { return d == d; }));
    } else {
      EXPECT_FALSE(sparse.fundamental.has_value()) << k;
    }
  }
  EXPECT_GT(compared, 300);
}

// Each point is followed on its own: asking about half of them gives those the distances they
// get when all are asked.
TEST(EpipolarCheckOnWalkingHalfsphere, EachPointIsJudgedOnItsOwn) {
  STILLSLAM_REQUIRE_SHARED(sequence,
                           "data/tum/rgbd_dataset_freiburg3_walking_halfsphere_10rgb_only");
  const Settings settings = load_settings(sequence / "orbslam_settings.yaml").settings;
  const std::vector<GreyFrame> frames = grey_frames(sequence, settings);
  EpipolarCheck all_points({}, settings.camera.camera);
  EpipolarCheck half_points({}, settings.camera.camera);
  int measured = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const std::size_t n = frames[k].features.size();
    const std::vector<bool> all(n, true);
    std::vector<bool> even(n, false);
    for (std::size_t i = 0; i < n; i += 2) {
      even[i] = true;
    }
    const EpipolarEvidence full = all_points.measure(frames[k].grey, frames[k].features, all, all);
    const EpipolarEvidence half =
        half_points.measure(frames[k].grey, frames[k].features, all, even);
    expect_same_distances(full, half, even, k);
    for (std::size_t i = 1; i < n; i += 2) {
      EXPECT_FALSE(half.measured(i)) << "not asked: frame " << k << " keypoint " << i;
    }
    measured += static_cast<int>(
        std::count_if(half.distance.begin(), half.distance.end(), [](double d) { return d == d; }));
  }
  EXPECT_GT(measured, 300);
}

}  // namespace
}  // namespace stillslam
