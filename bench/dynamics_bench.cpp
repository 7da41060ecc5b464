// The dynamics stage of a frame on consecutive real frames (bonn_crowd_f000-399, people walking
// through the view), part by part: instance masks from boxes and depth, the epipolar test, the
// whole keypoint classification (membership, epipolar test, region state, eq. 1), the moving
// objects' mask, the second feature extraction (from scratch, and on the first one's
// OrbImageCache as tracking runs it), and the whole stage (DynamicRejection::process, inline
// detection as in deterministic mode), and the real-time path of a frame the detector has not
// reached: an earlier frame's detections carried to it and re-cut from its depth. And the
// instance masks of the same frames without depth (mono, stereo): SINet on each person's box.
// The detector runs once per frame in setup and its boxes are replayed, so the network's time is
// not in any number here (detector_bench has it). Each iteration takes the next frame of the
// window in order (the epipolar test compares frames two apart), wrapping at its end.
//
//   dynamics_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include "stillslam/dynamics/carried_detections.hpp"
#include "stillslam/dynamics/dynamic_feature_filter.hpp"
#include "stillslam/dynamics/dynamic_rejection.hpp"
#include "stillslam/dynamics/epipolar_check.hpp"
#include "stillslam/dynamics/semantic_regions.hpp"
#include "stillslam/geometry/pose_interpolation.hpp"
#include "stillslam/io/rgbd_dataset.hpp"
#include "stillslam/semantics/instance_masks.hpp"
#include "stillslam/semantics/portrait_segmenter.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/system/run_statistics.hpp"
#include "stillslam/system/tracker_factory.hpp"
#include "stillslam/tracking/frame_builder.hpp"
#include "stillslam/util/stopwatch.hpp"
#include "support/build_paths.hpp"

namespace {

using namespace stillslam;

constexpr std::size_t kFirstFrame = 240;  // people walking across, chairs and tables
constexpr std::size_t kFrames = 30;       // one second of the sequence
// How far behind the detector is in the carried-path benchmark: 3 frames (100 ms), what a
// loaded 2-core machine shows; the detections before those give the people's own motion.
constexpr std::size_t kCarriedAge = 3;

// Replays the boxes the real detector found on each frame, looked up by the frame's pixels.
class ReplayedDetector final : public ObjectDetector {
 public:
  explicit ReplayedDetector(const std::map<const uchar*, std::vector<Detection>>* boxes)
      : boxes_(boxes) {}
  std::vector<Detection> detect(const cv::Mat& bgr) override {
    const auto found = boxes_->find(bgr.data);
    return found == boxes_->end() ? std::vector<Detection>{} : found->second;
  }
  [[nodiscard]] const ModelSpec& model() const override { return spec_; }
  [[nodiscard]] const std::vector<std::string>& class_names() const override { return names_; }
  [[nodiscard]] cv::Size input_size() const override { return {}; }

 private:
  const std::map<const uchar*, std::vector<Detection>>* boxes_;
  ModelSpec spec_{};
  std::vector<std::string> names_;
};

struct BenchFrame {
  RgbdFrame image;
  OrbFeatures features;                 // the first extraction, without a mask
  std::vector<Detection> boxes;         // the detector's, without masks
  std::vector<SemanticRegion> regions;  // boxes with their instance masks, by the class policy
  DynamicClassification classification;
  cv::Mat allowed;  // where the second extraction may find keypoints
  // The first extraction's pyramid, smoothed levels and FAST corners, as tracking keeps them
  // for the second (filled in setup; a second extraction only reads it).
  mutable OrbImageCache first_extraction;
  DetectedFrame detected;                // the boxes with their masks, as the detector publishes
  std::optional<SE3> ground_truth_pose;  // T_camera_world, for the carried detections' motion
};

struct Fixture {
  bool ready = false;
  std::string problem;
  Settings settings;
  std::shared_ptr<const CameraRig> rig;
  std::unique_ptr<FrameBuilder> builder;
  std::vector<BenchFrame> frames;
  std::map<const uchar*, std::vector<Detection>> boxes_by_pixels;

  [[nodiscard]] DynamicRejectionSettings rejection() const { return rejection_settings(settings); }
};

void prepare(Fixture& fixture) {
  const auto root = stillslam::test::shared_dir() / "data/bonn_crowd_f000-399";
  if (!std::filesystem::exists(root)) {
    fixture.problem = root.string() + " is absent (../shared): nothing to time";
    return;
  }
  fixture.settings = load_settings(root / "orbslam_settings.yaml").settings;
  fixture.settings.detector.models_dir = stillslam::test::shared_dir() / "models";
  fixture.rig = make_camera_rig(fixture.settings, SensorKind::rgbd);
  fixture.builder = std::make_unique<FrameBuilder>(fixture.rig, fixture.settings.orb);
  const RgbdDataset dataset = RgbdDataset::open_tum(root);
  RgbdImageExpectations expect;
  expect.width = fixture.settings.camera.camera.width();
  expect.height = fixture.settings.camera.camera.height();
  expect.depth_map_factor = fixture.settings.depth.depth_map_factor;
  expect.colour_order_rgb = fixture.settings.camera.colour_order_rgb;
  const auto detector = make_detector(fixture.settings.detector);
  DynamicFeatureFilter filter(fixture.settings.dynamics, fixture.settings.camera.camera);
  const DynamicsSettings& dynamics = fixture.settings.dynamics;
  fixture.frames.resize(kFrames);
  for (std::size_t k = 0; k < kFrames; ++k) {
    BenchFrame& frame = fixture.frames[k];
    frame.image = dataset.load(kFirstFrame + k, expect);
    frame.features = fixture.builder->extract(frame.image, {}, &frame.first_extraction);
    frame.boxes = detector->detect(frame.image.colour);
    std::vector<Detection> masked = frame.boxes;
    attach_instance_masks(masked, frame.image.depth, frame.image.grey.size(),
                          fixture.settings.masks);
    frame.detected = {masked, frame.image.timestamp, frame.image.depth, {}};
    fill_object_depths(frame.detected);  // as the detection thread publishes it
    if (dataset.ground_truth()) {
      if (const std::optional<SE3> world_from_camera =
              pose_at(*dataset.ground_truth(), frame.image.timestamp)) {
        frame.ground_truth_pose = world_from_camera->inverse();
      }
    }
    frame.regions = make_semantic_regions(std::move(masked), fixture.settings.class_policy);
    frame.classification = filter.classify(frame.image.grey, frame.features, frame.regions);
    const cv::Mat moving = dynamic_region_mask(frame.regions, frame.classification.region_moving,
                                               frame.image.grey.size(), dynamics.mask_margin_px);
    frame.allowed = 255 - moving;
    for (std::size_t i = 0; i < frame.features.size(); ++i) {
      if (frame.classification.dynamic[i]) {
        cv::circle(frame.allowed, frame.features.keypoints[i].pt, dynamics.reextract_radius_px,
                   cv::Scalar(0), cv::FILLED);
      }
    }
    fixture.boxes_by_pixels[frame.image.colour.data] = frame.boxes;
  }
  fixture.ready = true;
}

const Fixture& fixture() {
  static Fixture shared;
  static const bool prepared = [] {
    prepare(shared);
    if (!shared.ready) {
      std::cerr << "dynamics_bench: " << shared.problem << "\n";
    }
    return true;
  }();
  (void)prepared;
  return shared;
}

// Runs `body(frame)` on the window's frames in order; skips with the reason when there are none.
template <typename Body>
void over_frames(benchmark::State& state, Body body) {
  const Fixture& f = fixture();
  if (!f.ready) {
    state.SkipWithError(f.problem.c_str());
    return;
  }
  std::size_t next = 0;
  for (auto _ : state) {
    body(f.frames[next]);
    next = (next + 1) % f.frames.size();
  }
}

void BM_InstanceMasks(benchmark::State& state) {
  const Fixture& f = fixture();
  over_frames(state, [&](const BenchFrame& frame) {
    std::vector<Detection> detections = frame.boxes;
    attach_instance_masks(detections, frame.image.depth, frame.image.grey.size(), f.settings.masks);
    benchmark::DoNotOptimize(detections.data());
  });
}

// The same frames' masks without their depth, as a monocular run cuts them on the detection
// thread: the portrait segmenter on every person's box crop, eq. 4, other objects their boxes.
// Counters: each frame's time (median and p95 over the iterations, ms) and the objects per frame
// that got a mask (people whose SINet mask eq. 4 kept).
void BM_PortraitMasks(benchmark::State& state) {
  const Fixture& f = fixture();
  std::unique_ptr<PortraitSegmenter> segmenter;
  if (f.ready) {
    segmenter = std::make_unique<PortraitSegmenter>(
        PortraitSegmenterSettings{.models_dir = f.settings.detector.models_dir});
  }
  std::vector<double> frame_ms;
  double masked = 0.0;
  over_frames(state, [&](const BenchFrame& frame) {
    std::vector<Detection> detections = frame.boxes;
    const Stopwatch clock;
    attach_instance_masks(detections, cv::Mat(), frame.image.grey.size(), f.settings.masks,
                          {segmenter.get(), frame.image.colour});
    frame_ms.push_back(clock.elapsed_ms());
    masked += static_cast<double>(std::count_if(detections.begin(), detections.end(),
                                                [](const Detection& d) { return d.has_mask(); }));
    benchmark::DoNotOptimize(detections.data());
  });
  if (!frame_ms.empty()) {
    const TimingSummary summary = summarise(frame_ms);
    state.counters["frame_median_ms"] = summary.median;
    state.counters["frame_p95_ms"] = summary.p95;
    state.counters["masked_per_frame"] = masked / static_cast<double>(frame_ms.size());
  }
}

// The epipolar test alone, with the points `combined` judges (those in potentially dynamic
// regions' masks; the filter leaves out regions with fewer than eq. 4's minimum, so this is the
// upper bound) and, for the strategies that judge every movable box (ypl, yolov7_epipolar), all
// of those.
void epipolar_test(benchmark::State& state, bool judge_every_movable_box) {
  const Fixture& f = fixture();
  std::unique_ptr<EpipolarCheck> check;
  if (f.ready) {
    check = std::make_unique<EpipolarCheck>(f.settings.dynamics.epipolar, f.settings.camera.camera);
  }
  double judged_points = 0.0;
  double reference_pairs = 0.0;
  double tested_frames = 0.0;  // with a point to judge: the others build no flow pyramid
  over_frames(state, [&](const BenchFrame& frame) {
    const std::size_t n = frame.features.size();
    std::vector<bool> reference(n, true);
    std::vector<bool> judged(n, false);
    for (std::size_t i = 0; i < n; ++i) {
      for (const SemanticRegion& region : frame.regions) {
        if (region.is_movable() && region.in_box(frame.features.keypoints[i].pt)) {
          reference[i] = false;
          judged[i] = judged[i] || judge_every_movable_box ||
                      (region.motion.category == MotionCategory::potentially_dynamic &&
                       region.near_mask(frame.features.keypoints[i].pt,
                                        f.settings.dynamics.mask_margin_px));
        }
      }
    }
    const EpipolarEvidence evidence =
        check->measure(frame.image.grey, frame.features, reference, judged);
    const auto judged_here = std::count(judged.begin(), judged.end(), true);
    judged_points += static_cast<double>(judged_here);
    tested_frames += judged_here > 0 ? 1.0 : 0.0;
    reference_pairs += evidence.reference_pairs;
    benchmark::DoNotOptimize(evidence.distance.data());
  });
  if (state.iterations() > 0) {
    const auto frames = static_cast<double>(state.iterations());
    state.counters["judged_per_frame"] = judged_points / frames;
    state.counters["reference_pairs_per_frame"] = reference_pairs / frames;
    state.counters["tested_share"] = tested_frames / frames;
  }
}
void BM_EpipolarCombined(benchmark::State& state) {
  epipolar_test(state, false);
}
void BM_EpipolarEveryMovableBox(benchmark::State& state) {
  epipolar_test(state, true);
}

void BM_Classify(benchmark::State& state) {
  const Fixture& f = fixture();
  std::unique_ptr<DynamicFeatureFilter> filter;
  if (f.ready) {
    filter = std::make_unique<DynamicFeatureFilter>(f.settings.dynamics, f.settings.camera.camera);
  }
  over_frames(state, [&](const BenchFrame& frame) {
    const DynamicClassification result =
        filter->classify(frame.image.grey, frame.features, frame.regions);
    benchmark::DoNotOptimize(result.dynamic_frame);
  });
}

void BM_MovingObjectsMask(benchmark::State& state) {
  const Fixture& f = fixture();
  over_frames(state, [&](const BenchFrame& frame) {
    const cv::Mat mask =
        dynamic_region_mask(frame.regions, frame.classification.region_moving,
                            frame.image.grey.size(), f.settings.dynamics.mask_margin_px);
    benchmark::DoNotOptimize(mask.data);
  });
}

void BM_FirstExtraction(benchmark::State& state) {
  const Fixture& f = fixture();
  over_frames(state, [&](const BenchFrame& frame) {
    const OrbFeatures features = f.builder->extract(frame.image);
    benchmark::DoNotOptimize(features.descriptors.data);
  });
}

void BM_Reextraction(benchmark::State& state) {
  const Fixture& f = fixture();
  over_frames(state, [&](const BenchFrame& frame) {
    const OrbFeatures features = f.builder->extract(frame.image, frame.allowed);
    benchmark::DoNotOptimize(features.descriptors.data);
  });
}

// The second extraction as tracking runs it: on the first one's pyramid and FAST corners.
void BM_ReextractionReusingFirst(benchmark::State& state) {
  const Fixture& f = fixture();
  over_frames(state, [&](const BenchFrame& frame) {
    const OrbFeatures features =
        f.builder->extract(frame.image, frame.allowed, &frame.first_extraction);
    benchmark::DoNotOptimize(features.descriptors.data);
  });
}

// The whole stage as tracking calls it, detections replayed inline (deterministic mode).
void BM_WholeStage(benchmark::State& state) {
  const Fixture& f = fixture();
  std::unique_ptr<DynamicRejection> rejection;
  if (f.ready) {
    rejection = std::make_unique<DynamicRejection>(
        f.rejection(), f.settings.camera.camera,
        std::make_unique<InlineDetection>(std::make_unique<ReplayedDetector>(&f.boxes_by_pixels),
                                          f.settings.masks));
  }
  std::size_t kept = 0;
  over_frames(state, [&](const BenchFrame& frame) {
    RejectionOutcome outcome =
        rejection->process(frame.image, frame.features, [&](const cv::Mat& allowed) {
          return f.builder->extract(frame.image, allowed, &frame.first_extraction);
        });
    kept += outcome.kept.size();
    benchmark::DoNotOptimize(outcome.kept.descriptors.data);
  });
  if (state.iterations() > 0) {
    state.counters["kept_per_frame"] =
        static_cast<double>(kept) / static_cast<double>(state.iterations());
  }
}

// A frame the detector has not reached (real time): the detections of kCarriedAge frames
// before, moved by the camera's motion (ground truth here, the tracker's prediction in a run)
// and the people's own image motion, then re-cut from this frame's depth. This runs on the
// tracking thread, where a frame's own masks are cut on the detection thread.
void BM_CarriedDetections(benchmark::State& state) {
  const Fixture& f = fixture();
  std::unique_ptr<DetectionCarrier> carrier;
  if (f.ready) {
    const ClassPolicy& policy = f.settings.class_policy;
    carrier = std::make_unique<DetectionCarrier>(
        f.settings.camera.camera, f.settings.dynamics.carried_max_age_ms,
        [&policy](const Detection& detection) {
          return policy.lookup(detection.class_name).category == MotionCategory::dynamic;
        });
  }
  std::size_t next = 0;
  std::size_t carried_objects = 0;
  over_frames(state, [&](const BenchFrame&) {
    // The window's first frames have no earlier ones to carry from: start kCarriedAge + 1 in.
    const std::size_t current = kCarriedAge + 1 + next % (f.frames.size() - kCarriedAge - 1);
    ++next;
    const BenchFrame& frame = f.frames[current];
    const BenchFrame& newest = f.frames[current - kCarriedAge];
    const BenchFrame& previous = f.frames[current - kCarriedAge - 1];
    FrameDetections found;
    found.own_frame = false;
    found.newest = newest.detected;
    found.previous = previous.detected;
    found.has_previous = true;
    CarriedCameraMotion motion;
    if (frame.ground_truth_pose && newest.ground_truth_pose && previous.ground_truth_pose) {
      motion.current_from_newest = *frame.ground_truth_pose * newest.ground_truth_pose->inverse();
      motion.newest_from_previous =
          *newest.ground_truth_pose * previous.ground_truth_pose->inverse();
    }
    const std::vector<Detection> carried =
        carrier->carry_recut(found, frame.image.timestamp, motion, frame.image.grey.size(),
                             frame.image.depth, f.settings.masks);
    carried_objects += carried.size();
    benchmark::DoNotOptimize(carried.data());
  });
  if (state.iterations() > 0) {
    state.counters["carried_per_frame"] =
        static_cast<double>(carried_objects) / static_cast<double>(state.iterations());
  }
}

}  // namespace

BENCHMARK(BM_InstanceMasks)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PortraitMasks)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EpipolarCombined)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EpipolarEveryMovableBox)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Classify)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MovingObjectsMask)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FirstExtraction)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Reextraction)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReextractionReusingFirst)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WholeStage)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CarriedDetections)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
