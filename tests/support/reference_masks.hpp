#pragma once
// The hand-checked person masks of the TUM walking_xyz frame (shared/data/sprites, cut by
// dynaug's make_sprites.py: depth + grabCut + hand-drawn fixups, checked by eye) and the mask
// arithmetic the instance-mask tests compare with.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "stillslam/semantics/detection.hpp"
#include "support/build_paths.hpp"

namespace stillslam::test {

// The frame the sprites were cut from, relative to the shared dir.
inline constexpr const char* kWalkingXyzFrame =
    "data/tum/rgbd_dataset_freiburg3_walking_xyz_1frame";
inline constexpr const char* kWalkingXyzColour = "rgb/1341846313.592026.png";
inline constexpr const char* kWalkingXyzDepth = "depth/1341846313.592088.png";

inline double mask_iou(const cv::Mat& a, const cv::Mat& b) {
  const int intersection = cv::countNonZero(a & b);
  const int union_area = cv::countNonZero(a | b);
  return union_area > 0 ? static_cast<double>(intersection) / union_area : 0.0;
}

// The detection's mask (or its box, without one) as a full-image CV_8U mask.
inline cv::Mat full_image_mask(const Detection& detection, cv::Size size) {
  cv::Mat mask(size, CV_8U, cv::Scalar(0));
  if (detection.has_mask()) {
    mask(detection.mask_roi).setTo(255, detection.mask);
  } else {
    mask(pixel_rect(detection.box, size)).setTo(255);
  }
  return mask;
}

// Sprite `name`'s alpha (>= 128) placed at its sidecar's crop_xyxy top-left: the person's cut
// in the source frame. Empty (with a test failure) when the sprite cannot be read.
inline cv::Mat sprite_mask(const std::filesystem::path& sprites, const std::string& name,
                           cv::Size frame_size) {
  std::ifstream sidecar(sprites / (name + ".json"));
  const auto meta = nlohmann::json::parse(sidecar);
  const cv::Mat sprite = cv::imread((sprites / (name + ".png")).string(), cv::IMREAD_UNCHANGED);
  if (sprite.channels() != 4) {
    ADD_FAILURE() << name << ": not an RGBA sprite";
    return {};
  }
  cv::Mat alpha;
  cv::extractChannel(sprite, alpha, 3);
  cv::Mat truth(frame_size, CV_8U, cv::Scalar(0));
  const int x0 = meta["crop_xyxy"][0];
  const int y0 = meta["crop_xyxy"][1];
  truth(cv::Rect(x0, y0, alpha.cols, alpha.rows)).setTo(255, alpha >= 128);
  return truth;
}

// The hand-checked mask of person `name` in the walking_xyz frame: wxyz_p1 (the standing man) is
// his sprite's cut; wxyz_p0 (the seated man) is the fixture made from his sprite without the
// chair it holds and with the far lower leg it misses (tests/semantics/fixtures/README.md).
inline cv::Mat reference_mask(const std::filesystem::path& sprites, const std::string& name,
                              cv::Size frame_size) {
  if (name == "wxyz_p0") {
    const std::filesystem::path fixture =
        tests_dir() / "semantics/fixtures/walking_xyz_seated_man_mask.png";
    cv::Mat mask = cv::imread(fixture.string(), cv::IMREAD_GRAYSCALE);
    if (mask.size() != frame_size) {
      ADD_FAILURE() << fixture << ": missing or not " << frame_size;
      return {};
    }
    return mask >= 128;
  }
  return sprite_mask(sprites, name, frame_size);
}

}  // namespace stillslam::test
