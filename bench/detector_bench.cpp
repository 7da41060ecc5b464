// Median time of one detect() call (pre-processing, cv::dnn forward pass and decoding) per
// 640x480 TUM frame, for every shipped detector at its native input size, and the default
// model under a 1-thread OpenCV pool to show what cv::setNumThreads costs detection; and the
// SINet person mask per person crop (crop, 320x320 forward pass, softmax, resize back).
//   detector_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "stillslam/semantics/object_detector.hpp"
#include "stillslam/semantics/portrait_segmenter.hpp"
#include "support/build_paths.hpp"

namespace {

cv::Mat tum_frame() {
  return cv::imread((stillslam::test::shared_dir() /
                     "data/tum/rgbd_dataset_freiburg3_walking_xyz_1frame/rgb/1341846313.592026.png")
                        .string());
}

void detect_frame(benchmark::State& state, const std::string& model, cv::Size input_size,
                  int opencv_threads) {
  const cv::Mat frame = tum_frame();
  if (frame.empty()) {
    state.SkipWithError("shared TUM frame missing");
    return;
  }
  stillslam::DetectorSettings settings;
  settings.model = model;
  settings.models_dir = stillslam::test::shared_dir() / "models";
  settings.input_size = input_size;
  const int previous_threads = cv::getNumThreads();
  if (opencv_threads > 0) {
    cv::setNumThreads(opencv_threads);
  }
  const auto detector = stillslam::make_detector(settings);
  detector->detect(frame);  // first call allocates the network's buffers
  size_t detections = 0;
  for (auto _ : state) {
    const auto found = detector->detect(frame);
    detections = found.size();
    benchmark::DoNotOptimize(found.data());
  }
  state.counters["detections"] = static_cast<double>(detections);
  state.counters["opencv_threads"] = cv::getNumThreads();
  cv::setNumThreads(previous_threads);
}

// One segment() call on the standing man's box of the TUM frame (yolox_nano's box, 177x470).
void segment_person(benchmark::State& state) {
  const cv::Mat frame = tum_frame();
  if (frame.empty()) {
    state.SkipWithError("shared TUM frame missing");
    return;
  }
  stillslam::PortraitSegmenter segmenter({.models_dir = stillslam::test::shared_dir() / "models"});
  const cv::Rect box(462, 2, 177, 470);
  (void)segmenter.segment(frame, box);  // first call allocates the network's buffers
  for (auto _ : state) {
    const cv::Mat mask = segmenter.segment(frame, box);
    benchmark::DoNotOptimize(mask.data);
  }
}

void register_all() {
  const std::string models[] = {"yolox_nano", "yolo_fastest_1.1_xl", "yolo_fastest_1.1_body",
                                "fastestdet", "yolo_fastestv2"};
  for (const std::string& model : models) {
    benchmark::RegisterBenchmark(("detect_640x480/" + model).c_str(), detect_frame, model,
                                 cv::Size(), 0)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  // The default trims the letterbox's padding (416x320 for a 640x480 frame); an explicit size is
  // used as given, so this is the untrimmed 416x416 letterbox.
  benchmark::RegisterBenchmark("detect_640x480/yolox_nano@416x416_untrimmed", detect_frame,
                               std::string("yolox_nano"), cv::Size(416, 416), 0)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("detect_640x480/yolox_nano/opencv_threads:1", detect_frame,
                               std::string("yolox_nano"), cv::Size(), 1)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("segment_person_crop/sinet_portrait", segment_person)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
