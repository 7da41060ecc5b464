// Every decoder on hand-made output tensors whose correct boxes, scores and masks follow from
// the model family's published decoding; expected values are worked out in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "stillslam/semantics/coco_classes.hpp"
#include "stillslam/semantics/decoders.hpp"
#include "stillslam/semantics/object_detector.hpp"
#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

std::vector<std::string> coco_names() {
  std::vector<std::string> names;
  for (const std::string_view name : coco_class_names()) {
    names.emplace_back(name);
  }
  return names;
}

cv::Mat zeros(std::vector<int> shape) {
  return cv::Mat(shape, CV_32F, cv::Scalar(0));
}

void expect_box_near(const cv::Rect2f& actual, const cv::Rect2f& expected,
                     float tolerance = 1e-2f) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.width, expected.width, tolerance);
  EXPECT_NEAR(actual.height, expected.height, tolerance);
}

float logit(float p) {
  return std::log(p / (1.0f - p));
}

TEST(YoloxDecoder, DecodesGridCellsOfEachStrideAndMapsBackThroughTheLetterbox) {
  // 416² input: 52² + 26² + 13² = 3549 rows. A 640x480 image letterboxed top-left has scale 0.65.
  cv::Mat output = zeros({1, 3549, 85});
  const auto row = [&](int index) { return output.ptr<float>(0, index); };
  // Stride 16, cell (10, 5), row 2704 + 5·26 + 10: cx = 10.5·16 = 168, cy = 5.25·16 = 84,
  // w = 4·16 = 64, h = 8·16 = 128 → input box (136, 20, 64, 128); score 0.9·0.8 = 0.72.
  float* person = row(2704 + 5 * 26 + 10);
  person[0] = 0.5f;
  person[1] = 0.25f;
  person[2] = std::log(4.0f);
  person[3] = std::log(8.0f);
  person[4] = 0.9f;
  person[5 + 0] = 0.8f;
  // The same box from stride 8, cell (21, 10): cx = 21·8, cy = 10.5·8, w = 8·8, h = 16·8, with
  // a lower score 0.8·0.8 = 0.64: NMS must drop it.
  float* duplicate = row(10 * 52 + 21);
  duplicate[1] = 0.5f;
  duplicate[2] = std::log(8.0f);
  duplicate[3] = std::log(16.0f);
  duplicate[4] = 0.8f;
  duplicate[5 + 0] = 0.8f;
  // Stride 32, cell (3, 2), row 2704 + 676 + 2·13 + 3: box (80, 48, 32, 32), chair 0.5·0.9.
  float* chair = row(2704 + 676 + 2 * 13 + 3);
  chair[4] = 0.5f;
  chair[5 + 56] = 0.9f;
  // Below the 0.2 threshold: 0.3·0.5 = 0.15.
  float* weak = row(100);
  weak[4] = 0.3f;
  weak[5 + 2] = 0.5f;

  const ImageTransform transform =
      make_image_transform(ResizeMode::letterbox_top_left, {640, 480}, {416, 416});
  const auto detections =
      postprocess_detections(DecoderKind::yolox, {output}, transform, coco_names(),
                             {.score_threshold = 0.2f, .nms_iou_threshold = 0.45f});
  ASSERT_EQ(detections.size(), 2u);
  EXPECT_EQ(detections[0].class_name, "person");
  EXPECT_NEAR(detections[0].score, 0.72f, 1e-5f);
  expect_box_near(detections[0].box,
                  {136.0f / 0.65f, 20.0f / 0.65f, 64.0f / 0.65f, 128.0f / 0.65f});
  EXPECT_EQ(detections[1].class_name, "chair");
  EXPECT_EQ(detections[1].class_id, 56);
  EXPECT_NEAR(detections[1].score, 0.45f, 1e-5f);
  expect_box_near(detections[1].box, {80.0f / 0.65f, 48.0f / 0.65f, 32.0f / 0.65f, 32.0f / 0.65f});
  EXPECT_FALSE(detections[0].has_mask());
}

TEST(YoloxDecoder, RejectsATensorForAnotherInputSize) {
  const cv::Mat output = zeros({1, 100, 85});
  EXPECT_THROW(decode_yolox(output, {416, 416}, 0.2f), Error);
}

TEST(DarknetDecoder, ReadsNormalisedBoxesOfEveryYoloLayer) {
  // Two YOLO layers; a 640x480 image stretched to 320x320. Boxes are fractions of the image.
  cv::Mat coarse = zeros({3, 85});
  cv::Mat fine = zeros({2, 85});
  float* person = coarse.ptr<float>(1);
  person[0] = 0.5f;   // cx → 320 px
  person[1] = 0.25f;  // cy → 120 px
  person[2] = 0.2f;   // w → 128 px
  person[3] = 0.4f;   // h → 192 px
  person[4] = 0.95f;
  person[5 + 0] = 0.9f;  // already × objectness
  float* car = fine.ptr<float>(0);
  car[0] = 0.75f;
  car[1] = 0.75f;
  car[2] = 0.1f;
  car[3] = 0.1f;
  car[4] = 0.7f;
  car[5 + 2] = 0.6f;
  float* weak = fine.ptr<float>(1);
  weak[0] = weak[1] = weak[2] = weak[3] = 0.5f;
  weak[5 + 3] = 0.1f;

  const ImageTransform transform =
      make_image_transform(ResizeMode::stretch, {640, 480}, {320, 320});
  const auto detections =
      postprocess_detections(DecoderKind::darknet_yolo, {coarse, fine}, transform, coco_names(),
                             {.score_threshold = 0.25f});
  ASSERT_EQ(detections.size(), 2u);
  EXPECT_EQ(detections[0].class_name, "person");
  EXPECT_NEAR(detections[0].score, 0.9f, 1e-6f);
  expect_box_near(detections[0].box, {256.0f, 24.0f, 128.0f, 192.0f});
  EXPECT_EQ(detections[1].class_name, "car");
  expect_box_near(detections[1].box, {448.0f, 336.0f, 64.0f, 48.0f});
}

TEST(FastestDetDecoder, AppliesTanhOffsetsSigmoidSizesAndTheWeightedScore) {
  cv::Mat output = zeros({1, 85, 22, 22});
  const auto set = [&](int channel, int gy, int gx, float value) {
    output.ptr<float>(0, channel, gy)[gx] = value;
  };
  // Cell (gx 3, gy 7): tanh(dx) = 0.5, tanh(dy) = -0.25, sigmoid(w) = 0.25, sigmoid(h) = 0.5.
  set(0, 7, 3, 0.81f);
  set(1, 7, 3, std::atanh(0.5f));
  set(2, 7, 3, std::atanh(-0.25f));
  set(3, 7, 3, logit(0.25f));
  set(4, 7, 3, logit(0.5f));
  set(5 + 2, 7, 3, 0.9f);
  // A weak cell: 0.1^0.6 · 0.1^0.4 = 0.1.
  set(0, 1, 1, 0.1f);
  set(5 + 0, 1, 1, 0.1f);

  const ImageTransform transform =
      make_image_transform(ResizeMode::stretch, {640, 480}, {352, 352});
  const auto detections = postprocess_detections(DecoderKind::fastestdet, {output}, transform,
                                                 coco_names(), {.score_threshold = 0.5f});
  ASSERT_EQ(detections.size(), 1u);
  EXPECT_EQ(detections[0].class_name, "car");
  // 0.81^0.6 · 0.9^0.4
  EXPECT_NEAR(detections[0].score, std::pow(0.81f, 0.6f) * std::pow(0.9f, 0.4f), 1e-5f);
  // cx = 3.5/22 of 640, cy = 6.75/22 of 480, w = 0.25 of 640, h = 0.5 of 480.
  const float cx = 3.5f / 22.0f * 640.0f;
  const float cy = 6.75f / 22.0f * 480.0f;
  expect_box_near(detections[0].box, {cx - 80.0f, cy - 120.0f, 160.0f, 240.0f});
}

TEST(YoloFastestV2Decoder, UsesEachStridesAnchorsAndPerAnchorObjectness) {
  // 352² input: 22² stride-16 rows then 11² stride-32 rows; 95 = 3·4 box + 3 obj + 80 classes.
  cv::Mat output = zeros({605, 95});
  // Stride 16, cell (5, 4), anchor 1 (37.88 x 51.48): x 0.5, y 0.75, w 0.5, h 0.75 →
  // cx = (1 − 0.5 + 5)·16 = 88, cy = (1.5 − 0.5 + 4)·16 = 80, w = 1²·37.88, h = 1.5²·51.48.
  float* near_row = output.ptr<float>(4 * 22 + 5);
  near_row[4 * 1 + 0] = 0.5f;
  near_row[4 * 1 + 1] = 0.75f;
  near_row[4 * 1 + 2] = 0.5f;
  near_row[4 * 1 + 3] = 0.75f;
  near_row[12 + 1] = 0.9f;
  near_row[15 + 0] = 0.8f;
  // Stride 32, cell (5, 5), anchor 0 (126.91 x 78.23): x = y = 0.25, w = h = 0.5 →
  // cx = cy = (0.5 − 0.5 + 5)·32 = 160, w = 126.91, h = 78.23; dog 0.6·0.5 = 0.3.
  float* far_row = output.ptr<float>(484 + 5 * 11 + 5);
  far_row[0] = far_row[1] = 0.25f;
  far_row[2] = far_row[3] = 0.5f;
  far_row[12 + 0] = 0.6f;
  far_row[15 + 16] = 0.5f;

  // A 704x352 image: x halves, y stays.
  const ImageTransform transform =
      make_image_transform(ResizeMode::stretch, {704, 352}, {352, 352});
  const auto detections = postprocess_detections(DecoderKind::yolo_fastestv2, {output}, transform,
                                                 coco_names(), {.score_threshold = 0.25f});
  ASSERT_EQ(detections.size(), 2u);
  EXPECT_EQ(detections[0].class_name, "person");
  EXPECT_NEAR(detections[0].score, 0.72f, 1e-5f);
  const float w1 = 37.88f;
  const float h1 = 2.25f * 51.48f;
  expect_box_near(detections[0].box, {(88.0f - w1 / 2) * 2.0f, 80.0f - h1 / 2, w1 * 2.0f, h1});
  EXPECT_EQ(detections[1].class_name, "dog");
  EXPECT_NEAR(detections[1].score, 0.3f, 1e-5f);
  expect_box_near(detections[1].box,
                  {(160.0f - 126.91f / 2) * 2.0f, 160.0f - 78.23f / 2, 126.91f * 2.0f, 78.23f});
}

// A 320x240 image letterboxed (centred) into 640x640: scale 2, 80 px of padding above and below.
ImageTransform ultralytics_transform() {
  return make_image_transform(ResizeMode::letterbox_centered, {320, 240}, {640, 640});
}

struct HandMadeRow {
  cv::Rect2f input_box;  // network-input pixels
  float objectness;      // YOLOv5 only
  int class_id;
  float class_score;
  int mask_channel;  // coefficient 1 on this prototype channel, 0 elsewhere; -1 none
};

// The same rows in YOLOv5's [1, N, 5 + C + M] and YOLOv8's [1, 4 + C + M, N] layouts.
cv::Mat yolov5_tensor(const std::vector<HandMadeRow>& rows, int masks) {
  cv::Mat tensor = zeros({1, static_cast<int>(rows.size()), 85 + masks});
  for (size_t i = 0; i < rows.size(); ++i) {
    float* v = tensor.ptr<float>(0, static_cast<int>(i));
    const HandMadeRow& r = rows[i];
    v[0] = r.input_box.x + r.input_box.width / 2;
    v[1] = r.input_box.y + r.input_box.height / 2;
    v[2] = r.input_box.width;
    v[3] = r.input_box.height;
    v[4] = r.objectness;
    v[5 + r.class_id] = r.class_score;
    if (r.mask_channel >= 0 && masks > 0) {
      v[85 + r.mask_channel] = 1.0f;
    }
  }
  return tensor;
}

cv::Mat yolov8_tensor(const std::vector<HandMadeRow>& rows, int masks) {
  const int n = static_cast<int>(rows.size());
  cv::Mat tensor = zeros({1, 84 + masks, n});
  const auto at = [&](int channel, int anchor) -> float& {
    return tensor.ptr<float>(0, channel)[anchor];
  };
  for (int i = 0; i < n; ++i) {
    const HandMadeRow& r = rows[static_cast<size_t>(i)];
    at(0, i) = r.input_box.x + r.input_box.width / 2;
    at(1, i) = r.input_box.y + r.input_box.height / 2;
    at(2, i) = r.input_box.width;
    at(3, i) = r.input_box.height;
    at(4 + r.class_id, i) = r.objectness * r.class_score;  // v8 has no objectness
    if (r.mask_channel >= 0 && masks > 0) {
      at(84 + r.mask_channel, i) = 1.0f;
    }
  }
  return tensor;
}

std::vector<HandMadeRow> detection_rows() {
  const cv::Rect2f box(220.0f, 270.0f, 200.0f, 100.0f);  // image (110, 95, 100, 50)
  return {
      {{0, 0, 10, 10}, 0.2f, 0, 0.9f, -1},  // objectness 0.2: below threshold in v5 and v8
      {box, 0.9f, 0, 0.9f, -1},             // person 0.81
      {box, 0.9f, 0, 0.8f, -1},             // same box, person 0.72: suppressed
      {box, 0.9f, 1, 0.7f, -1},             // same box, bicycle 0.63: another class, kept
  };
}

void expect_detection_rows(const std::vector<Detection>& detections) {
  ASSERT_EQ(detections.size(), 2u);
  EXPECT_EQ(detections[0].class_name, "person");
  EXPECT_NEAR(detections[0].score, 0.81f, 1e-5f);
  expect_box_near(detections[0].box, {110.0f, 95.0f, 100.0f, 50.0f});
  EXPECT_EQ(detections[1].class_name, "bicycle");
  EXPECT_NEAR(detections[1].score, 0.63f, 1e-5f);
  expect_box_near(detections[1].box, {110.0f, 95.0f, 100.0f, 50.0f});
}

TEST(UltralyticsDecoder, Yolov5ScoresObjectnessTimesClassAndUndoesTheCentredLetterbox) {
  const auto detections =
      postprocess_detections(DecoderKind::yolov5, {yolov5_tensor(detection_rows(), 0)},
                             ultralytics_transform(), coco_names(), {.score_threshold = 0.25f});
  expect_detection_rows(detections);
}

TEST(UltralyticsDecoder, Yolov8ReadsTheChannelsFirstLayout) {
  const auto detections =
      postprocess_detections(DecoderKind::yolov8, {yolov8_tensor(detection_rows(), 0)},
                             ultralytics_transform(), coco_names(), {.score_threshold = 0.25f});
  expect_detection_rows(detections);
}

TEST(UltralyticsDecoder, RejectsAChannelCountThatDoesNotMatchTheClassList) {
  const cv::Mat output = zeros({1, 10, 90});
  EXPECT_THROW(decode_yolov5(output, 80, 0, 0.25f), Error);
  EXPECT_THROW(decode_yolov8(zeros({1, 90, 10}), 80, 0, 0.25f), Error);
}

// Prototypes [1, 32, 160, 160] (stride 4 over the 640² input): channel 0 is +8 on the
// prototype rectangle x ∈ [55, 80), y ∈ [55, 70) and −8 elsewhere; channel 1 likewise on
// x ∈ [90, 110), y ∈ [80, 95).
cv::Mat hand_made_prototypes() {
  cv::Mat protos(std::vector<int>{1, 32, 160, 160}, CV_32F, cv::Scalar(0));
  const auto fill = [&](int channel, cv::Rect inside) {
    cv::Mat plane(160, 160, CV_32F, protos.ptr<float>(0, channel));
    plane.setTo(-8.0f);
    plane(inside).setTo(8.0f);
  };
  fill(0, cv::Rect(55, 55, 25, 15));
  fill(1, cv::Rect(90, 80, 20, 15));
  return protos;
}

std::vector<HandMadeRow> segmentation_rows() {
  return {
      // Input box (220, 220, 200, 200) = prototype (55, 55, 50, 50) = image (110, 70, 100, 100).
      {{220.0f, 220.0f, 200.0f, 200.0f}, 0.9f, 0, 0.9f, 0},
      // Input box (340, 300, 120, 100) = prototype (85, 75, 30, 25) = image (170, 110, 60, 50).
      {{340.0f, 300.0f, 120.0f, 100.0f}, 0.9f, 56, 0.8f, 1},
  };
}

// Image pixel u samples prototype coordinate ((u + 0.5)·2)/4 − 0.5 = u/2 − 0.25 and row v
// samples ((v + 0.5)·2 + 80)/4 − 0.5 = v/2 + 19.75. The bilinear sigmoid crosses 0.5 half-way
// between an inside and an outside prototype pixel, so channel 0's rectangle covers image
// u ∈ [110, 160), v ∈ [70, 100) (50 x 30 = 1500 px) and channel 1's covers u ∈ [180, 220),
// v ∈ [120, 150) (40 x 30 = 1200 px).
void expect_segmentation(const std::vector<Detection>& detections) {
  ASSERT_EQ(detections.size(), 2u);
  const Detection& person = detections[0];
  EXPECT_EQ(person.class_name, "person");
  expect_box_near(person.box, {110.0f, 70.0f, 100.0f, 100.0f});
  ASSERT_TRUE(person.has_mask());
  EXPECT_EQ(person.mask.type(), CV_8U);
  EXPECT_EQ(person.mask_roi, cv::Rect(110, 70, 100, 100));
  EXPECT_EQ(person.mask.size(), person.mask_roi.size());
  EXPECT_EQ(mask_area(person), 1500);
  EXPECT_EQ(cv::countNonZero(person.mask(cv::Rect(0, 0, 50, 30))), 1500);
  EXPECT_TRUE(covers(person, {110.5f, 70.5f}));
  EXPECT_TRUE(covers(person, {159.5f, 99.5f}));
  EXPECT_FALSE(covers(person, {160.5f, 85.0f}));  // in the box, outside the mask
  EXPECT_FALSE(covers(person, {130.0f, 100.5f}));

  const Detection& chair = detections[1];
  EXPECT_EQ(chair.class_name, "chair");
  EXPECT_EQ(chair.mask_roi, cv::Rect(170, 110, 60, 50));
  EXPECT_EQ(mask_area(chair), 1200);
  EXPECT_EQ(cv::countNonZero(chair.mask(cv::Rect(10, 10, 40, 30))), 1200);
  EXPECT_TRUE(covers(chair, {180.5f, 120.5f}));
  EXPECT_FALSE(covers(chair, {179.5f, 130.0f}));
}

TEST(UltralyticsDecoder, Yolov5SegBuildsMasksFromCoefficientsAndPrototypes) {
  const auto detections = postprocess_detections(
      DecoderKind::yolov5_seg, {yolov5_tensor(segmentation_rows(), 32), hand_made_prototypes()},
      ultralytics_transform(), coco_names(), {.score_threshold = 0.25f});
  expect_segmentation(detections);
}

TEST(UltralyticsDecoder, Yolov8SegFindsThePrototypesWhateverTheOutputOrder) {
  const auto detections = postprocess_detections(
      DecoderKind::yolov8_seg, {hand_made_prototypes(), yolov8_tensor(segmentation_rows(), 32)},
      ultralytics_transform(), coco_names(), {.score_threshold = 0.25f});
  expect_segmentation(detections);
}

TEST(UltralyticsDecoder, MaskIsCroppedToItsBox) {
  // Channel 0's rectangle, but a box that covers only its left half (prototype x < 67.5).
  const std::vector<HandMadeRow> rows{{{220.0f, 220.0f, 50.0f, 200.0f}, 0.9f, 0, 0.9f, 0}};
  const auto detections = postprocess_detections(
      DecoderKind::yolov5_seg, {yolov5_tensor(rows, 32), hand_made_prototypes()},
      ultralytics_transform(), coco_names(), {.score_threshold = 0.25f});
  ASSERT_EQ(detections.size(), 1u);
  // Image box (110, 70, 25, 100): u ∈ [110, 135) of the rectangle's rows v ∈ [70, 100).
  EXPECT_EQ(detections[0].mask_roi, cv::Rect(110, 70, 25, 100));
  EXPECT_EQ(mask_area(detections[0]), 25 * 30);
}

TEST(UltralyticsDecoder, SegmentationModelWithoutPrototypesIsAnError) {
  EXPECT_THROW(
      postprocess_detections(DecoderKind::yolov8_seg, {yolov8_tensor(segmentation_rows(), 32)},
                             ultralytics_transform(), coco_names(), {}),
      Error);
}

TEST(Postprocess, ClipsBoxesToTheImage) {
  cv::Mat output = zeros({1, 1, 85});
  float* v = output.ptr<float>(0, 0);
  v[0] = 10.0f;  // cx
  v[1] = 320.0f;
  v[2] = 100.0f;  // reaches x = −40 in the input
  v[3] = 50.0f;
  v[4] = 1.0f;
  v[5] = 1.0f;
  const auto detections = postprocess_detections(DecoderKind::yolov5, {output},
                                                 ultralytics_transform(), coco_names(), {});
  ASSERT_EQ(detections.size(), 1u);
  // Input x ∈ [−40, 60) → image [−20, 30) → clipped to [0, 30).
  expect_box_near(detections[0].box, {0.0f, 107.5f, 30.0f, 25.0f});
}

}  // namespace
}  // namespace stillslam
