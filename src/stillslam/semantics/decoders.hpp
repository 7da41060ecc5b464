#pragma once
// Decoders of each detector family's raw output tensors into candidates in network-input
// pixels. They are pure functions of the tensors, so tests feed them hand-made tensors whose
// correct boxes are known. Shapes are checked; a tensor of the wrong shape throws
// stillslam::Error naming the decoder and the shape, since it means a wrong or mis-exported model.
#include <array>
#include <opencv2/core.hpp>
#include <span>
#include <vector>

#include "stillslam/semantics/image_transform.hpp"
#include "stillslam/semantics/nms.hpp"

namespace stillslam {

// YOLOX (decode_in_inference=False export): [1, N, 5 + C] rows for strides 8, 16, 32 in order,
// each stride's grid row-major; row = [o0, o1, o2, o3, objectness, C class scores] with
// objectness and class scores already sigmoid-ed. For cell (gx, gy) of stride s:
// cx = (o0 + gx) s, cy = (o1 + gy) s, w = exp(o2) s, h = exp(o3) s; score = obj * cls.
std::vector<Candidate> decode_yolox(const cv::Mat& output, cv::Size input_size,
                                    float score_threshold);

// Darknet "region"/YOLO layers as cv::dnn returns them: per layer [rows, 5 + C], row =
// [cx, cy, w, h normalised to the input, objectness, C class scores already × objectness].
std::vector<Candidate> decode_darknet(std::span<const cv::Mat> outputs, cv::Size input_size,
                                      float score_threshold);

// FastestDet: [1, 5 + C, H, W]; per cell obj (sigmoid-ed), dx, dy (raw: tanh), w, h (raw:
// sigmoid, relative to the input), C class probabilities (softmax-ed). Score =
// obj^0.6 · cls^0.4 (FastestDet's own weighting); cx = (gx + tanh dx) / W, cy = (gy + tanh dy) / H.
std::vector<Candidate> decode_fastestdet(const cv::Mat& output, cv::Size input_size,
                                         float score_threshold);

// Yolo-FastestV2's anchors for COCO (pixels at 352×352), three per output stride.
struct YoloFastestV2Anchors {
  std::array<int, 2> strides{16, 32};
  std::array<std::array<cv::Size2f, 3>, 2> sizes{{
      {{{12.64f, 19.39f}, {37.88f, 51.48f}, {55.71f, 138.31f}}},
      {{{126.91f, 78.23f}, {131.57f, 214.55f}, {279.92f, 258.87f}}},
  }};
};

// Yolo-FastestV2 (hpc203 export): [cells, 4·3 + 3 + C], the stride-16 grid then the stride-32
// grid, row-major, everything sigmoid-ed. Row = 3 × [x, y, w, h], 3 objectness, C class
// scores shared by the anchors. Anchor a of cell (gx, gy), stride s:
// cx = (2x − 0.5 + gx) s, cy = (2y − 0.5 + gy) s, w = (2w)² anchor_w, h = (2h)² anchor_h;
// score = obj_a · cls.
std::vector<Candidate> decode_yolo_fastestv2(const cv::Mat& output, cv::Size input_size,
                                             float score_threshold,
                                             const YoloFastestV2Anchors& anchors = {});

// Ultralytics YOLOv5 export: [1, N, 5 + C + M], row = [cx, cy, w, h in input pixels,
// objectness, C class scores, M mask coefficients (M = 32 for -seg, 0 otherwise)], all
// sigmoid-ed except the box and coefficients. Score = obj · cls.
std::vector<Candidate> decode_yolov5(const cv::Mat& output, int num_classes,
                                     int num_mask_coefficients, float score_threshold);

// Ultralytics YOLOv8 export: [1, 4 + C + M, N] (channels first, no objectness): cx, cy, w, h
// in input pixels, C class scores, M mask coefficients. Score = max class score.
std::vector<Candidate> decode_yolov8(const cv::Mat& output, int num_classes,
                                     int num_mask_coefficients, float score_threshold);

// YOLO-seg instance mask of one detection (Ultralytics' process_mask): sigmoid(coefficients ·
// prototypes) at prototype resolution ([1, M, mh, mw], covering the whole network input),
// sampled bilinearly at each image pixel of `image_roi`, thresholded, cropped to the box.
// Returns CV_8U 0/255 of image_roi's size (box-local, as Detection::mask).
cv::Mat decode_instance_mask(const cv::Mat& prototypes, std::span<const float> coefficients,
                             const cv::Rect2f& input_box, const ImageTransform& transform,
                             const cv::Rect& image_roi, float threshold);

}  // namespace stillslam
