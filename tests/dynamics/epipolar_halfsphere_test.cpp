// The epipolar test on real frames with two people (TUM fr3 walking_halfsphere, first 10
// colour frames, each judged against the frame two before it, the default frame gap):
// keypoints on the people should lie farther than ε from their epipolar lines, keypoints of the
// still room nearer. "On a person" is the central
// part of a detected person box (the box edges hold background); "room" is outside every box.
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

}  // namespace
}  // namespace stillslam
