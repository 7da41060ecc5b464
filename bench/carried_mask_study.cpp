// How good an earlier frame's masks are once carried to a later frame, by age: what fixes the
// default of Dynamics.carriedMaskMaxAgeMs. Every frame of a sequence is detected (with its depth
// masks) once; then for each age k (frames) and frame i, frame i-k's detections (with frame
// i-k-1's for the people's own motion) are carried to frame i as real-time tracking does, the
// camera motion from a trajectory with frame i's pose predicted at constant velocity from frames
// i-1 and i-2, as the tracker predicts it. Each of frame i's own masks of a class that moves by
// itself is scored against the carried mask of the same class that overlaps it most: pixel IoU,
// precision (carried pixels on the object) and recall (object pixels under the carried mask); an
// object without one scores 0. "re-cut" is what tracking uses: the warped boxes' masks cut
// again from frame i's depth (recut_from_depth); "warped" the warped masks themselves;
// "unwarped" the earlier masks left where they were.
// On a sequence with ground-truth masks (dynaug's masks.txt) the re-cut masks of the classes that
// move by themselves are also scored against the truth, pixel by pixel over all frames (their
// union against the moving objects' union): "truth P R", and at age 0 the frames' own masks, the
// most a carried mask can reach.
//
//   carried_mask_study --dataset ../shared/data/bonn_crowd_f000-399
//                      --trajectory /tmp/bonn_det/trajectory.txt --max-age 12
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <vector>

#include "stillslam/dynamics/carried_detections.hpp"
#include "stillslam/io/ground_truth_masks.hpp"
#include "stillslam/io/rgbd_dataset.hpp"
#include "stillslam/io/trajectory_io.hpp"
#include "stillslam/semantics/detection_provider.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/system/run_dataset.hpp"

namespace {

namespace fs = std::filesystem;
using namespace stillslam;

cv::Mat full_mask(const Detection& detection, cv::Size size) {
  cv::Mat image(size, CV_8U, cv::Scalar(0));
  const cv::Rect roi = pixel_rect(detection.box, size);
  if (detection.has_mask() && detection.mask.size() == roi.size()) {
    detection.mask.copyTo(image(roi));
  } else if (!roi.empty()) {
    image(roi).setTo(255);
  }
  return image;
}

struct Score {
  double iou = 0.0, precision = 0.0, recall = 0.0;
  int objects = 0;
  void add(const cv::Mat& truth, const cv::Mat& carried) {
    ++objects;
    const double both = cv::countNonZero(truth & carried);
    const double either = cv::countNonZero(truth | carried);
    const double carried_area = cv::countNonZero(carried);
    const double truth_area = cv::countNonZero(truth);
    iou += either > 0 ? both / either : 0.0;
    precision += carried_area > 0 ? both / carried_area : 0.0;
    recall += truth_area > 0 ? both / truth_area : 0.0;
  }
  [[nodiscard]] std::string row() const {
    const double n = std::max(1, objects);
    return fmt::format("{:6.3f} {:6.3f} {:6.3f}", iou / n, precision / n, recall / n);
  }
};

// Each own mask against the most overlapping carried mask of its class.
void score_frame(const std::vector<Detection>& own, const std::vector<Detection>& carried,
                 const ClassPolicy& policy, cv::Size size, Score& score) {
  for (const Detection& truth : own) {
    if (policy.lookup(truth.class_name).category != MotionCategory::dynamic) {
      continue;
    }
    const cv::Mat truth_mask = full_mask(truth, size);
    cv::Mat best = cv::Mat::zeros(size, CV_8U);
    int best_overlap = 0;
    for (const Detection& candidate : carried) {
      if (candidate.class_id != truth.class_id) {
        continue;
      }
      const cv::Mat mask = full_mask(candidate, size);
      const int overlap = cv::countNonZero(mask & truth_mask);
      if (overlap > best_overlap) {
        best_overlap = overlap;
        best = mask;
      }
    }
    score.add(truth_mask, best);
  }
}

// Pixels of the moving objects' masks against the ground truth's, summed over frames.
struct TruthScore {
  double both = 0.0, carried = 0.0, truth = 0.0;
  void add(const cv::Mat& truth_mask, const std::vector<Detection>& detections,
           const ClassPolicy& policy, cv::Size size) {
    cv::Mat moving(size, CV_8U, cv::Scalar(0));
    for (const Detection& detection : detections) {
      if (policy.lookup(detection.class_name).category == MotionCategory::dynamic) {
        moving |= full_mask(detection, size);
      }
    }
    const cv::Mat moving_truth = truth_mask > 0;
    both += cv::countNonZero(moving & moving_truth);
    carried += cv::countNonZero(moving);
    truth += cv::countNonZero(moving_truth);
  }
  [[nodiscard]] std::string row() const {
    return fmt::format("{:6.3f} {:6.3f}", carried > 0 ? both / carried : 0.0,
                       truth > 0 ? both / truth : 0.0);
  }
};

std::optional<SE3> pose_near(const Trajectory& trajectory, double timestamp) {
  for (const StampedPose& pose : trajectory) {
    if (std::abs(pose.timestamp - timestamp) < 0.005) {
      return pose.pose.inverse();  // T_camera_world
    }
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"carried-mask quality by age"};
  fs::path dataset_dir;
  fs::path trajectory_file;
  int max_age = 12;
  std::size_t first = 0;
  std::size_t last = 0;
  app.add_option("--dataset", dataset_dir, "TUM-layout folder")->required();
  app.add_option("--trajectory", trajectory_file, "camera poses (TUM format)")->required();
  app.add_option("--max-age", max_age, "oldest age in frames");
  app.add_option("--first", first, "first frame scored");
  app.add_option("--last", last, "last frame scored (0 = the last)");
  CLI11_PARSE(app, argc, argv);

  Settings settings = load_settings(dataset_dir / "orbslam_settings.yaml").settings;
  const RgbdDataset dataset = RgbdDataset::open_tum(dataset_dir);
  const Trajectory trajectory = read_tum_trajectory(trajectory_file);
  const RgbdImageExpectations expect = rgbd_image_expectations(settings);
  if (last == 0 || last >= dataset.size()) {
    last = dataset.size() - 1;
  }
  const std::size_t start = first > static_cast<std::size_t>(max_age) + 2
                                ? first - static_cast<std::size_t>(max_age) - 2
                                : 0;
  InlineDetection detector(make_detector(settings.detector), settings.masks);
  std::map<std::size_t, DetectedFrame> detected;
  std::map<std::size_t, std::optional<SE3>> poses;
  const std::optional<GroundTruthMasks> truth_masks = GroundTruthMasks::find(dataset_dir);
  std::map<std::size_t, cv::Mat> truth;
  for (std::size_t i = start; i <= last; ++i) {
    const RgbdFrame image = dataset.load(i, expect);
    detected[i] = detector.detections_for({image.colour, image.depth, image.timestamp}).newest;
    poses[i] = pose_near(trajectory, image.timestamp);
    if (truth_masks) {
      truth[i] = truth_masks->load(image.timestamp);
    }
  }
  // Frames scored against the truth: those with a ground-truth mask.
  const auto has_truth = [&](std::size_t i) { return truth.contains(i) && !truth[i].empty(); };
  const cv::Size size(expect.width, expect.height);
  const ClassPolicy& policy = settings.class_policy;
  const auto moves_by_itself = [&](const Detection& d) {
    return policy.lookup(d.class_name).category == MotionCategory::dynamic;
  };
  const DetectionCarrier carrier(settings.camera.camera, 1e9, moves_by_itself);
  const double frame_ms = 1000.0 / settings.camera.fps;
  std::cout << fmt::format("{:>4} {:>7} {:>7}   {:^20}   {:^20}   {:^20}{}\n", "age", "ms",
                           "objects", "re-cut IoU P R", "warped IoU P R", "unwarped IoU P R",
                           truth_masks ? "   truth P R" : "");
  if (truth_masks) {
    TruthScore own;
    for (std::size_t i = std::max(first, std::size_t{2}); i <= last; ++i) {
      if (has_truth(i)) {
        own.add(truth[i], detected[i].detections, policy, size);
      }
    }
    std::cout << fmt::format("{:4d} {:7.0f} {:>7}   {:^20}   {:^20}   {:^20}   {}\n", 0, 0.0, "-",
                             "-", "-", "-", own.row());
  }
  for (int age = 1; age <= max_age; ++age) {
    Score recut;
    Score warped;
    Score unwarped;
    TruthScore recut_truth;
    for (std::size_t i = std::max(first, static_cast<std::size_t>(age) + 2); i <= last; ++i) {
      const std::size_t source = i - static_cast<std::size_t>(age);
      FrameDetections found;
      found.own_frame = false;
      found.newest = detected[source];
      found.previous = detected[source - 1];
      found.has_previous = true;
      CarriedCameraMotion motion;
      const auto& current = poses[i - 1];
      const auto& before = poses[i - 2];
      if (current && before && poses[source] && poses[source - 1]) {
        const SE3 predicted = (*current * before->inverse()) * *current;
        motion.current_from_newest = predicted * poses[source]->inverse();
        motion.newest_from_previous = *poses[source] * poses[source - 1]->inverse();
      }
      const double time = detected[i].timestamp;
      std::vector<Detection> carried = carrier.carry(found, time, motion, size);
      score_frame(detected[i].detections, carried, policy, size, warped);
      recut_from_depth(carried, detected[i].depth, size, settings.masks);
      score_frame(detected[i].detections, carried, policy, size, recut);
      if (has_truth(i)) {
        recut_truth.add(truth[i], carried, policy, size);
      }
      score_frame(detected[i].detections, detected[source].detections, policy, size, unwarped);
    }
    std::cout << fmt::format("{:4d} {:7.0f} {:7d}   {}   {}   {}{}\n", age, age * frame_ms,
                             warped.objects, recut.row(), warped.row(), unwarped.row(),
                             truth_masks ? "   " + recut_truth.row() : "");
  }
  return 0;
}
