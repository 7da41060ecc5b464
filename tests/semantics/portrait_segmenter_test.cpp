// SINet person masks on box crops: its decoding on hand-made logits, its checksummed loading,
// agreement with the export that has the softmax built in, and its masks on real TUM frames
// (walking_xyz against the hand-checked masks, the ten walking_halfsphere frames).
#include "stillslam/semantics/portrait_segmenter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>

#include "stillslam/semantics/detection_provider.hpp"
#include "stillslam/semantics/instance_masks.hpp"
#include "stillslam/semantics/object_detector.hpp"
#include "stillslam/util/error.hpp"
#include "support/reference_masks.hpp"
#include "support/shared_data.hpp"
#include "support/temp_dir.hpp"

namespace stillslam {
namespace {

namespace fs = std::filesystem;
using test::full_image_mask;
using test::mask_iou;

// [1, 2, 1, 3] logits: background, then person.
cv::Mat two_channel_logits(const std::vector<float>& background, const std::vector<float>& person) {
  const int shape[] = {1, 2, 1, 3};
  cv::Mat logits(4, shape, CV_32F);
  for (int u = 0; u < 3; ++u) {
    const int background_at[] = {0, 0, 0, u};
    const int person_at[] = {0, 1, 0, u};
    logits.at<float>(background_at) = background[static_cast<std::size_t>(u)];
    logits.at<float>(person_at) = person[static_cast<std::size_t>(u)];
  }
  return logits;
}

TEST(PersonProbability, IsTheSoftmaxOfThePersonChannel) {
  const cv::Mat probability =
      person_probability(two_channel_logits({0.0f, 2.0f, -1.0f}, {0.0f, 0.0f, 1.0f}), 1);
  ASSERT_EQ(probability.size(), cv::Size(3, 1));
  EXPECT_NEAR(probability.at<float>(0, 0), 0.5, 1e-6);
  EXPECT_NEAR(probability.at<float>(0, 1), 1.0 / (1.0 + std::exp(2.0)), 1e-6);
  EXPECT_NEAR(probability.at<float>(0, 2), 1.0 / (1.0 + std::exp(-2.0)), 1e-6);
  // The other channel is the complement.
  const cv::Mat background =
      person_probability(two_channel_logits({0.0f, 2.0f, -1.0f}, {0.0f, 0.0f, 1.0f}), 0);
  EXPECT_NEAR(background.at<float>(0, 1), 1.0 - probability.at<float>(0, 1), 1e-6);
}

TEST(PersonProbability, StaysFiniteOnConfidentLogits) {
  const cv::Mat probability =
      person_probability(two_channel_logits({-500.0f, 500.0f, 0.0f}, {500.0f, -500.0f, 0.0f}), 1);
  EXPECT_FLOAT_EQ(probability.at<float>(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(probability.at<float>(0, 1), 0.0f);
}

TEST(PersonProbability, RejectsOtherShapes) {
  EXPECT_THROW((void)person_probability(cv::Mat(4, 4, CV_32F, cv::Scalar(0)), 1), Error);
  EXPECT_THROW((void)person_probability(two_channel_logits({0, 0, 0}, {0, 0, 0}), 2), Error);
}

TEST(PortraitBlob, NormalisesAsSinetWasTrained) {
  const SegmenterSpec spec = find_segmenter("sinet_portrait");
  const cv::Mat crop(50, 30, CV_8UC3, cv::Scalar(10, 120, 250));
  const cv::Mat blob = make_portrait_blob(crop, spec);
  ASSERT_EQ(blob.dims, 4);
  EXPECT_EQ(blob.size[1], 3);
  EXPECT_EQ(blob.size[2], 320);
  EXPECT_EQ(blob.size[3], 320);
  const double bgr[] = {10.0, 120.0, 250.0};
  for (int c = 0; c < 3; ++c) {
    const int at[] = {0, c, 160, 100};
    EXPECT_NEAR(blob.at<float>(at), (bgr[c] - spec.mean[c]) / spec.std[c] / 255.0, 1e-6) << c;
  }
}

std::string segmenter_error_of(const PortraitSegmenterSettings& settings) {
  try {
    PortraitSegmenter segmenter(settings);
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

TEST(PortraitSegmenter, MissingModelFileIsAnErrorNamingIt) {
  test::TempDir dir;
  const std::string message = segmenter_error_of({.models_dir = dir.path()});
  EXPECT_NE(message.find((dir.path() / "sinet_portrait" / "SINet.onnx").string()),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("missing"), std::string::npos) << message;
  EXPECT_NE(segmenter_error_of({.model = "sinet_v9"}).find("sinet_portrait"), std::string::npos);
}

TEST(PortraitSegmenter, TruncatedModelFailsItsChecksumAndCvDnnAlike) {
  STILLSLAM_REQUIRE_SHARED(models, "models/sinet_portrait");
  test::TempDir dir;
  fs::create_directories(dir.path() / "sinet_portrait");
  const fs::path onnx = dir.path() / "sinet_portrait" / "SINet.onnx";
  fs::copy_file(models / "SINet.onnx", onnx);
  fs::permissions(onnx, fs::perms::owner_write, fs::perm_options::add);
  fs::resize_file(onnx, 100000);
  std::string message = segmenter_error_of({.models_dir = dir.path()});
  EXPECT_NE(message.find(onnx.string()), std::string::npos) << message;
  EXPECT_NE(message.find("sha256"), std::string::npos) << message;
  message = segmenter_error_of({.models_dir = dir.path(), .verify_checksums = false});
  EXPECT_NE(message.find(onnx.string()), std::string::npos) << message;
  EXPECT_NE(message.find("cv::dnn"), std::string::npos) << message;
}

cv::Mat read_colour(const fs::path& path) {
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  EXPECT_FALSE(image.empty()) << path;
  return image;
}

PortraitSegmenterSettings shared_settings() {
  return {.models_dir = test::shared_dir() / "models"};
}

// Our decoding of SINet.onnx's logits must be what upstream's SINet_Softmax.onnx (the same
// weights with the softmax as the last layer) says: channel order and softmax both.
TEST(PortraitSegmenter, DecodesTheLogitsAsTheSoftmaxExportDoes) {
  STILLSLAM_REQUIRE_SHARED(models, "models/sinet_portrait");
  const cv::Mat crop = read_colour(models / "bus_person_crop.png");
  const SegmenterSpec spec = find_segmenter("sinet_portrait");
  const cv::Mat blob = make_portrait_blob(crop, spec);
  auto forward = [&](const std::string& file) {
    cv::dnn::Net net = cv::dnn::readNetFromONNX((models / file).string());
    net.setInput(blob);
    return net.forward().clone();
  };
  const cv::Mat ours = person_probability(forward("SINet.onnx"), spec.person_channel);
  const cv::Mat softmax = forward("SINet_Softmax.onnx");
  ASSERT_EQ(softmax.dims, 4);
  ASSERT_EQ(softmax.size[1], 2);
  const cv::Mat theirs = softmax.reshape(1, 2).row(1).reshape(1, softmax.size[2]);
  EXPECT_LT(cv::norm(ours, theirs, cv::NORM_INF), 1e-4);
}

TEST(PortraitSegmenter, SegmentsTheManInTheBusCrop) {
  STILLSLAM_REQUIRE_SHARED(models, "models/sinet_portrait");
  const cv::Mat crop = read_colour(models / "bus_person_crop.png");  // 185x495, a standing man
  PortraitSegmenter segmenter(shared_settings());
  const cv::Mat mask = segmenter.segment(crop, cv::Rect({0, 0}, crop.size()));
  ASSERT_EQ(mask.size(), crop.size());
  ASSERT_EQ(mask.type(), CV_8U);
  const double share = static_cast<double>(cv::countNonZero(mask)) / mask.total();
  std::cout << "[ SINet ] bus crop person share: " << share << "\n";
  EXPECT_EQ(mask.at<unsigned char>(200, 90), 255);  // his coat
  EXPECT_EQ(mask.at<unsigned char>(60, 90), 255);   // his face
  EXPECT_EQ(mask.at<unsigned char>(30, 170), 0);    // the bus window behind him
  EXPECT_EQ(mask.at<unsigned char>(250, 175), 0);   // the bus's blue side beside him
  // SINet, a portrait model, also gives him some of the pavement between and below his feet
  // (checked by eye on an overlay); the whole mask is 0.58 of the crop.
  EXPECT_GT(share, 0.4);
  EXPECT_LT(share, 0.7);
}

TEST(PortraitSegmenter, BoxOutsideTheImageGivesNoMask) {
  STILLSLAM_REQUIRE_SHARED(models, "models/sinet_portrait");
  PortraitSegmenter segmenter(shared_settings());
  const cv::Mat image(100, 100, CV_8UC3, cv::Scalar(90, 90, 90));
  EXPECT_TRUE(segmenter.segment(image, {200, 200, 20, 20}).empty());
  EXPECT_EQ(segmenter.segment(image, {80, 80, 40, 40}).size(), cv::Size(20, 20));
}

std::vector<Detection> people_in(ObjectDetector& detector, const cv::Mat& colour) {
  std::vector<Detection> people;
  for (Detection& detection : detector.detect(colour)) {
    if (detection.class_name == "person") {
      people.push_back(std::move(detection));
    }
  }
  return people;
}

std::unique_ptr<ObjectDetector> default_detector() {
  return make_detector(DetectorSettings{.models_dir = test::shared_dir() / "models"});
}

TEST(PortraitMasks, MatchTheHandCheckedMasksOfBothPeopleInWalkingXyz) {
  STILLSLAM_REQUIRE_SHARED(frame, test::kWalkingXyzFrame);
  STILLSLAM_REQUIRE_SHARED(sprites, "data/sprites");
  STILLSLAM_REQUIRE_SHARED(models, "models/sinet_portrait");
  STILLSLAM_REQUIRE_SHARED(detector_models, "models/yolox_nano");
  const cv::Mat colour = read_colour(frame / test::kWalkingXyzColour);
  // The boxes come from yolox_nano at its untrimmed 416x416 letterbox, pinned so that this test
  // measures SINet, not the detector's defaults: SINet's wxyz_p0 mask moves with a few pixels of
  // box (IoU 0.722 with this box, 0.696 with the box checked by eye, 0.677 with the default
  // trimmed input's box, which is 2 px wider and 3 px taller).
  std::vector<Detection> people =
      people_in(*make_detector(DetectorSettings{.models_dir = test::shared_dir() / "models",
                                                .input_size = cv::Size(416, 416)}),
                colour);
  PortraitSegmenter segmenter(shared_settings());
  // RGB only: no depth, so the masks are SINet's.
  attach_instance_masks(people, cv::Mat(), colour.size(), InstanceMaskSettings{},
                        {&segmenter, colour});
  for (const char* name : {"wxyz_p0", "wxyz_p1"}) {
    const cv::Mat truth = test::reference_mask(sprites, name, colour.size());
    ASSERT_FALSE(truth.empty()) << name;
    double best = 0.0;
    double box_best = 0.0;
    for (const Detection& person : people) {
      best = std::max(best, mask_iou(full_image_mask(person, colour.size()), truth));
      Detection box_only = person;
      box_only.mask.release();
      box_best = std::max(box_best, mask_iou(full_image_mask(box_only, colour.size()), truth));
    }
    std::cout << "[ SINet mask IoU ] " << name << ": " << best << " (box alone " << box_best
              << ")\n";
    // Measured 0.722 (wxyz_p0; the depth mask reaches 0.836 there) and 0.879 (wxyz_p1; depth
    // 0.880), with the 0.25 crop margin. A 0.1 margin gave 0.66 / 0.79 (against wxyz_p0's sprite
    // with its chair), cut too tight for a portrait model.
    EXPECT_GE(best, std::string(name) == "wxyz_p0" ? 0.7 : 0.85) << name;
    EXPECT_GT(best, box_best + 0.2) << name;
  }
}

// The ten walking_halfsphere frames (RGB only, no reference masks): the seated man on the left
// and the man bent over the desk on the right. Both get a SINet mask in every frame, covering
// a plausible share of the box, and each man's mask changes little from frame to frame (30 Hz,
// a slowly moving camera): a decoding that flickered or lost a person would fail.
TEST(PortraitMasks, FollowBothPeopleThroughTheWalkingHalfsphereFrames) {
  STILLSLAM_REQUIRE_SHARED(folder,
                           "data/tum/rgbd_dataset_freiburg3_walking_halfsphere_10rgb_only/rgb");
  STILLSLAM_REQUIRE_SHARED(models, "models/sinet_portrait");
  STILLSLAM_REQUIRE_SHARED(detector_models, "models/yolox_nano");
  std::vector<fs::path> frames;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() == ".png") {
      frames.push_back(entry.path());
    }
  }
  std::sort(frames.begin(), frames.end());
  ASSERT_EQ(frames.size(), 10U);
  const auto detector = default_detector();
  PortraitSegmenter segmenter(shared_settings());
  // Per man (0 = left, 1 = right), his full-image mask in the previous frame.
  std::array<cv::Mat, 2> previous;
  double lowest_share = 1.0, highest_share = 0.0, lowest_consistency = 1.0;
  for (const fs::path& path : frames) {
    SCOPED_TRACE(path.filename().string());
    const cv::Mat colour = read_colour(path);
    // Each man is the best-scored person on his side of the frame (detections come sorted).
    std::vector<Detection> people;
    for (const bool left : {true, false}) {
      for (const Detection& person : people_in(*detector, colour)) {
        if ((person.box.x + person.box.width / 2 < colour.cols / 2) == left) {
          people.push_back(person);
          break;
        }
      }
    }
    ASSERT_EQ(people.size(), 2U);
    attach_instance_masks(people, cv::Mat(), colour.size(), InstanceMaskSettings{},
                          {&segmenter, colour});
    for (std::size_t man = 0; man < 2; ++man) {
      ASSERT_TRUE(people[man].has_mask()) << man;
      const double share =
          static_cast<double>(mask_area(people[man])) / people[man].mask_roi.area();
      lowest_share = std::min(lowest_share, share);
      highest_share = std::max(highest_share, share);
      const cv::Mat mask = full_image_mask(people[man], colour.size());
      if (!previous[man].empty()) {
        lowest_consistency = std::min(lowest_consistency, mask_iou(mask, previous[man]));
      }
      previous[man] = mask;
    }
  }
  std::cout << "[ SINet halfsphere ] mask share of box " << lowest_share << " .. " << highest_share
            << ", lowest frame-to-frame IoU " << lowest_consistency << "\n";
  // Measured 0.40 .. 0.69 of the box, and 0.59 at the worst step: SINet is not steady from
  // frame to frame even where the people barely move (on overlays its masks now and then take
  // in a chair, the desk or the wall beside a man).
  EXPECT_GE(lowest_share, 0.3);
  EXPECT_LE(highest_share, 0.85);
  EXPECT_GE(lowest_consistency, 0.55);
}

// SINet is the third source: only for people, only without a model mask and without depth,
// only when a segmenter is given.
TEST(PortraitMasks, AreUsedOnlyForPeopleWithoutAModelMaskOrDepth) {
  STILLSLAM_REQUIRE_SHARED(frame, test::kWalkingXyzFrame);
  STILLSLAM_REQUIRE_SHARED(models, "models/sinet_portrait");
  const cv::Mat colour = read_colour(frame / test::kWalkingXyzColour);
  cv::Mat depth;
  cv::imread((frame / test::kWalkingXyzDepth).string(), cv::IMREAD_UNCHANGED)
      .convertTo(depth, CV_32F, 1.0 / 5000.0);
  PortraitSegmenter segmenter(shared_settings());
  const PortraitMasks portrait{&segmenter, colour};
  Detection person;
  person.class_name = "person";
  person.box = cv::Rect2f(462, 2, 177, 470);  // the standing man
  const cv::Rect roi = pixel_rect(person.box, colour.size());
  Detection chair = person;
  chair.class_name = "chair";
  Detection segmented = person;  // a -seg model's own mask
  segmented.mask = cv::Mat(roi.size(), CV_8U, cv::Scalar(0));
  segmented.mask(cv::Rect(0, 0, roi.width, roi.height / 2)).setTo(255);

  std::vector<Detection> rgb_only{person, chair, segmented};
  attach_instance_masks(rgb_only, cv::Mat(), colour.size(), InstanceMaskSettings{}, portrait);
  ASSERT_TRUE(rgb_only[0].has_mask());
  EXPECT_EQ(cv::norm(rgb_only[0].mask, segmenter.segment(colour, roi), cv::NORM_INF), 0.0);
  EXPECT_FALSE(rgb_only[1].has_mask());  // SINet knows people only
  EXPECT_EQ(cv::countNonZero(rgb_only[2].mask), cv::countNonZero(segmented.mask));

  std::vector<Detection> rgbd{person};
  std::vector<Detection> depth_alone{person};
  attach_instance_masks(rgbd, depth, colour.size(), InstanceMaskSettings{}, portrait);
  attach_instance_masks(depth_alone, depth, colour.size(), InstanceMaskSettings{});
  ASSERT_TRUE(rgbd[0].has_mask());
  EXPECT_EQ(cv::norm(rgbd[0].mask, depth_alone[0].mask, cv::NORM_INF), 0.0);

  std::vector<Detection> no_segmenter{person};
  attach_instance_masks(no_segmenter, cv::Mat(), colour.size(), InstanceMaskSettings{});
  EXPECT_FALSE(no_segmenter[0].has_mask());
}

TEST(PortraitSegmenter, AnInputSizeTheExportCannotTakeIsAnErrorNamingIt) {
  STILLSLAM_REQUIRE_SHARED(models, "models/sinet_portrait");
  PortraitSegmenterSettings settings = shared_settings();
  settings.input_size = {256, 256};
  const std::string message = segmenter_error_of(settings);
  EXPECT_NE(message.find("256x256"), std::string::npos) << message;
  EXPECT_NE(message.find("only takes 320x320"), std::string::npos) << message;
  settings.input_size = {320, 320};  // its own size, said explicitly
  EXPECT_EQ(segmenter_error_of(settings), "no error");
}

// The detector of the wiring tests: the standing man of walking_xyz, as a box.
class StandingManDetector final : public ObjectDetector {
 public:
  std::vector<Detection> detect(const cv::Mat&) override {
    Detection person;
    person.class_id = 0;
    person.class_name = "person";
    person.score = 0.9f;
    person.box = cv::Rect2f(462, 2, 177, 470);
    return {person};
  }
  [[nodiscard]] const ModelSpec& model() const override { return spec_; }
  [[nodiscard]] const std::vector<std::string>& class_names() const override { return names_; }
  [[nodiscard]] cv::Size input_size() const override { return {64, 64}; }

 private:
  ModelSpec spec_{};
  std::vector<std::string> names_{"person"};
};

// What `run` wires in (make_detector_for): the detector, then eq. 4's choice per person box.
Detection detected_person(std::unique_ptr<PortraitSegmenter> portrait, const cv::Mat& colour,
                          const cv::Mat& depth = {}) {
  MaskedDetector detector(std::make_unique<StandingManDetector>(), InstanceMaskSettings{},
                          std::move(portrait));
  double detect_ms = 0.0;
  double masks_ms = 0.0;
  DetectedFrame found = detector.detect({colour, depth, 1.0}, detect_ms, masks_ms);
  EXPECT_EQ(found.detections.size(), 1U);
  return found.detections.empty() ? Detection{} : found.detections[0];
}

// An RGB-only frame with the model present: the person box gets the segmenter's mask of its
// crop (eq. 4 keeps it: it covers more than t_o = 0.25 of the box); on an RGB-D frame the depth
// layer, as without a segmenter.
TEST(PortraitMasks, AreWhatTheDetectorGivesPeopleOnFramesWithoutDepth) {
  STILLSLAM_REQUIRE_SHARED(frame, test::kWalkingXyzFrame);
  STILLSLAM_REQUIRE_SHARED(models, "models/sinet_portrait");
  const cv::Mat colour = read_colour(frame / test::kWalkingXyzColour);
  const PortraitMaskSettings settings{PortraitMaskUse::when_present, shared_settings()};
  const Detection person = detected_person(make_portrait_segmenter(settings), colour);
  ASSERT_TRUE(person.has_mask());
  PortraitSegmenter reference(shared_settings());
  const cv::Mat expected = reference.segment(colour, person.mask_roi);
  EXPECT_EQ(cv::norm(person.mask, expected, cv::NORM_INF), 0.0);
  const double share = static_cast<double>(cv::countNonZero(person.mask)) / person.mask_roi.area();
  EXPECT_GT(share, 0.25);  // eq. 4's t_o: the mask, not the box
  EXPECT_LT(share, 0.9);   // and tighter than the box

  cv::Mat depth;
  cv::imread((frame / test::kWalkingXyzDepth).string(), cv::IMREAD_UNCHANGED)
      .convertTo(depth, CV_32F, 1.0 / 5000.0);
  const Detection with_depth = detected_person(make_portrait_segmenter(settings), colour, depth);
  const Detection depth_alone = detected_person(nullptr, colour, depth);
  ASSERT_TRUE(with_depth.has_mask());
  EXPECT_EQ(cv::norm(with_depth.mask, depth_alone.mask, cv::NORM_INF), 0.0);
}

// Without the model file: auto falls back to the box (no mask: covers() answers by the box),
// 1 is an error naming the file, 0 never looks.
TEST(PortraitMasks, WithoutTheModelAutoKeepsTheBoxAndOnIsAnError) {
  STILLSLAM_REQUIRE_SHARED(frame, test::kWalkingXyzFrame);
  const cv::Mat colour = read_colour(frame / test::kWalkingXyzColour);
  test::TempDir empty_models;
  PortraitMaskSettings settings{PortraitMaskUse::when_present, {.models_dir = empty_models.path()}};
  std::unique_ptr<PortraitSegmenter> segmenter = make_portrait_segmenter(settings);
  EXPECT_EQ(segmenter, nullptr);
  const Detection person = detected_person(std::move(segmenter), colour);
  EXPECT_FALSE(person.has_mask());
  EXPECT_TRUE(covers(person, {470.0f, 460.0f}));  // a box corner: the box is the mask

  settings.use = PortraitMaskUse::required;
  try {
    (void)make_portrait_segmenter(settings);
    ADD_FAILURE() << "a missing model with Semantics.portraitMasks=1 must be an error";
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find((empty_models.path() / "sinet_portrait" / "SINet.onnx").string()),
              std::string::npos)
        << message;
  }
  settings.use = PortraitMaskUse::off;
  EXPECT_EQ(make_portrait_segmenter(settings), nullptr);
}

}  // namespace
}  // namespace stillslam
