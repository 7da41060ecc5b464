// Real pretrained detectors on real images. The expected person boxes were read by eye from
// grid overlays of each image (x, y, width, height in pixels; a person cut by the image border
// ends at the border); each must be matched by its own detection of the person class with
// IoU >= 0.6.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "stillslam/semantics/class_policy.hpp"
#include "stillslam/semantics/object_detector.hpp"
#include "stillslam/util/error.hpp"
#include "support/shared_data.hpp"

namespace stillslam {
namespace {

constexpr float kMinIou = 0.6f;

struct ImageFixture {
  std::string image;  // relative to the shared dir
  std::vector<cv::Rect2f> people;
};

// bus.jpg (810x1080): the man in the beige coat, the man in the black coat, the man cut by the
// right border (head at the top right), and the half-visible person at the left border.
const ImageFixture kBus{
    "models/test_images/bus.jpg",
    {{50, 400, 195, 500}, {220, 405, 125, 452}, {670, 395, 140, 482}, {0, 555, 78, 320}}};

// zidane.jpg (1280x720): the pointing man, box of his body (his outstretched forearm, which
// lies in front of the other man up to x = 1150, is left out: every detector here gives that
// forearm to the other man, and a box reaching it would be mostly background), and the man on
// the right.
const ImageFixture kZidane{"models/test_images/zidane.jpg",
                           {{125, 200, 540, 520}, {750, 42, 385, 678}}};

// TUM fr3/walking_xyz: the man seated on the left, the man standing on the right.
const ImageFixture kWalkingXyz{
    "data/tum/rgbd_dataset_freiburg3_walking_xyz_1frame/rgb/1341846313.592026.png",
    {{48, 120, 192, 352}, {478, 5, 162, 475}}};

// The first 10 frames of TUM fr3/walking_halfsphere: the man seated on the left, the man bent
// over the desk on the right.
std::vector<ImageFixture> halfsphere_frames() {
  const std::string folder = "data/tum/rgbd_dataset_freiburg3_walking_halfsphere_10rgb_only/rgb/";
  return {
      {folder + "1341846434.710184.png", {{45, 206, 190, 274}, {350, 270, 245, 210}}},
      {folder + "1341846434.746225.png", {{43, 215, 190, 265}, {355, 273, 238, 207}}},
      {folder + "1341846434.778203.png", {{41, 218, 180, 262}, {350, 278, 240, 202}}},
      {folder + "1341846434.810024.png", {{40, 220, 175, 260}, {343, 285, 237, 195}}},
      {folder + "1341846434.846345.png", {{40, 218, 175, 262}, {337, 293, 235, 187}}},
      {folder + "1341846434.878202.png", {{42, 212, 172, 268}, {330, 297, 233, 183}}},
      {folder + "1341846434.914148.png", {{50, 220, 160, 260}, {327, 302, 238, 178}}},
      {folder + "1341846434.946443.png", {{67, 207, 158, 273}, {330, 303, 227, 177}}},
      {folder + "1341846434.978088.png", {{70, 210, 155, 270}, {327, 310, 250, 170}}},
      {folder + "1341846435.014019.png", {{75, 213, 150, 267}, {327, 313, 258, 167}}},
  };
}

DetectorSettings settings_for(const std::string& model) {
  DetectorSettings settings;
  settings.model = model;
  settings.models_dir = test::shared_dir() / "models";
  return settings;
}

cv::Mat read_image(const std::filesystem::path& path) {
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  EXPECT_FALSE(image.empty()) << path;
  return image;
}

// Every expected person is matched by a distinct person detection with IoU >= kMinIou
// (greedy: each expected box takes the best still-unused detection).
void expect_people_found(ObjectDetector& detector, const ImageFixture& fixture) {
  SCOPED_TRACE(fixture.image + " with " + detector.model().name);
  const cv::Mat image = read_image(test::shared_dir() / fixture.image);
  ASSERT_FALSE(image.empty());
  const std::vector<Detection> detections = detector.detect(image);
  const ClassPolicy policy = ClassPolicy::ypl();
  std::vector<bool> used(detections.size(), false);
  for (const cv::Rect2f& expected : fixture.people) {
    float best_iou = 0.0f;
    int best = -1;
    for (size_t i = 0; i < detections.size(); ++i) {
      // "person" for COCO models, "body" for the person-only model: both are the person class.
      if (used[i] || policy_class_key(detections[i].class_name) != "person") {
        continue;
      }
      const float iou = intersection_over_union(expected, detections[i].box);
      if (iou > best_iou) {
        best_iou = iou;
        best = static_cast<int>(i);
      }
    }
    EXPECT_GE(best_iou, kMinIou) << "person at (" << expected.x << ", " << expected.y << ", "
                                 << expected.width << ", " << expected.height << ")";
    if (best >= 0) {
      used[static_cast<size_t>(best)] = true;
      EXPECT_EQ(policy.lookup(detections[static_cast<size_t>(best)].class_name).category,
                MotionCategory::dynamic);
    }
  }
  for (const Detection& detection : detections) {
    EXPECT_GE(detection.box.x, 0.0f);
    EXPECT_GE(detection.box.y, 0.0f);
    EXPECT_LE(detection.box.br().x, static_cast<float>(image.cols) + 1e-3f);
    EXPECT_LE(detection.box.br().y, static_cast<float>(image.rows) + 1e-3f);
    EXPECT_FALSE(detection.has_mask());
    EXPECT_EQ(mask_area(detection), static_cast<int>(std::lround(detection.box.area())));
  }
}

class DefaultDetector : public ::testing::Test {
 protected:
  void SetUp() override {
    STILLSLAM_REQUIRE_SHARED(model, "models/yolox_nano");
    detector_ = make_detector(DetectorSettings{.models_dir = model.parent_path()});
  }
  std::unique_ptr<ObjectDetector> detector_;
};

TEST_F(DefaultDetector, IsYoloxNano) {
  EXPECT_EQ(detector_->model().name, "yolox_nano");
  EXPECT_EQ(detector_->input_size(), cv::Size(416, 416));
  EXPECT_EQ(detector_->class_names().size(), 80u);
}

TEST_F(DefaultDetector, FindsEveryPersonInBusJpg) {
  expect_people_found(*detector_, kBus);
  // And the bus itself.
  const auto detections = detector_->detect(read_image(test::shared_dir() / kBus.image));
  const bool has_bus = std::any_of(detections.begin(), detections.end(),
                                   [](const Detection& d) { return d.class_name == "bus"; });
  EXPECT_TRUE(has_bus);
}

TEST_F(DefaultDetector, FindsBothPeopleInZidaneJpg) {
  expect_people_found(*detector_, kZidane);
}

TEST_F(DefaultDetector, FindsBothPeopleInTheWalkingXyzFrame) {
  expect_people_found(*detector_, kWalkingXyz);
}

TEST_F(DefaultDetector, FindsBothPeopleInEveryWalkingHalfsphereFrame) {
  for (const ImageFixture& frame : halfsphere_frames()) {
    expect_people_found(*detector_, frame);
  }
}

TEST_F(DefaultDetector, AcceptsGreyImagesAndRejectsEmptyOnes) {
  cv::Mat grey;
  cv::cvtColor(read_image(test::shared_dir() / kZidane.image), grey, cv::COLOR_BGR2GRAY);
  EXPECT_FALSE(detector_->detect(grey).empty());
  EXPECT_THROW(detector_->detect(cv::Mat()), Error);
}

TEST_F(DefaultDetector, ScoresAreSortedAndAboveTheThreshold) {
  const auto detections = detector_->detect(read_image(test::shared_dir() / kBus.image));
  ASSERT_FALSE(detections.empty());
  for (size_t i = 0; i < detections.size(); ++i) {
    EXPECT_GT(detections[i].score, detector_->model().default_score_threshold);
    EXPECT_LE(detections[i].score, 1.0f);
    if (i > 0) {
      EXPECT_LE(detections[i].score, detections[i - 1].score);
    }
  }
}

// The other backends on the clearly visible people (the small ones are weaker at the
// half-visible person of bus.jpg, so it is the default model's test only).
class EveryBackend : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryBackend, FindsThePeopleInZidaneAndWalkingXyz) {
  STILLSLAM_REQUIRE_SHARED(model_dir, "models/" + GetParam());
  const auto detector = make_detector(settings_for(GetParam()));
  expect_people_found(*detector, kZidane);
  expect_people_found(*detector, kWalkingXyz);
}

INSTANTIATE_TEST_SUITE_P(SharedModels, EveryBackend,
                         ::testing::Values("yolox_nano", "yolo_fastest_1.1_xl",
                                           "yolo_fastest_1.1_body", "fastestdet", "yolo_fastestv2"),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

TEST(DetectorInputSize, YoloxAtTheFramesAspectFindsTheSamePeople) {
  // 416x320 keeps a 640x480 frame's aspect: no padding to compute.
  STILLSLAM_REQUIRE_SHARED(model_dir, "models/yolox_nano");
  DetectorSettings settings = settings_for("yolox_nano");
  settings.input_size = {416, 320};
  const auto detector = make_detector(settings);
  expect_people_found(*detector, kWalkingXyz);
  expect_people_found(*detector, halfsphere_frames().front());
}

}  // namespace
}  // namespace stillslam
