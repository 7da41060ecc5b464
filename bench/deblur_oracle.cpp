// Is it the kernel or the deconvolution? On a blurred copy written by `stillslam blur` (whose
// blur the ground truth made), each pair of consecutive frames is matched four ways: the sharp
// original, the blurred copy, the copy deblurred by the motion deblurrer with the ground-truth
// velocity (the kernel the run would draw if its prediction were exact), and with the
// constant-velocity prediction the tracker makes, from the true poses of the two frames before. A
// match counts when its keypoint, lifted with the first frame's depth and moved by the ground-truth
// motion, lands within 3 px of its partner: correct matches per pair, medians over the pairs.
// If the exact kernel does not raise them above the blurred frames', the deconvolution itself
// costs what it should win.
//
//   deblur_oracle --blurred /tmp/blur_bonn40 [--step 4] [--features 1000]
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/features2d.hpp>
#include <vector>

#include "stillslam/enhance/motion_deblur.hpp"
#include "stillslam/geometry/pose_interpolation.hpp"
#include "stillslam/io/image_validation.hpp"
#include "stillslam/io/rgbd_dataset.hpp"
#include "stillslam/settings/settings.hpp"
#include "stillslam/util/error.hpp"

namespace {

using namespace stillslam;

double median(std::vector<double> values) {
  if (values.empty()) {
    return 0.0;
  }
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// The ground truth's twist per second at `time`, as motion_blur_kernel takes it:
// T_cam(t)_cam(0) = exp(t * velocity), from a central difference over 5 ms.
std::optional<Vector6d> true_velocity(const Trajectory& truth, double time) {
  constexpr double kStep = 5e-3;
  const auto before = pose_at(truth, time - kStep);
  const auto after = pose_at(truth, time + kStep);
  if (!before || !after) {
    return std::nullopt;
  }
  return (after->inverse() * *before).log() / (2.0 * kStep);
}

// The motion from frame `from` to frame `to` per second, from exact poses. For frame k, (k-2,
// k-1) is the tracker's constant-velocity prediction; (k-1, k) is what a second pass would have
// once frame k is tracked.
std::optional<Vector6d> frame_motion(const Trajectory& truth,
                                     const std::vector<RgbdFrameRecord>& records, std::size_t from,
                                     std::size_t to) {
  const auto older = pose_at(truth, records[from].timestamp);
  const auto newer = pose_at(truth, records[to].timestamp);
  const double interval = records[to].timestamp - records[from].timestamp;
  if (!older || !newer || !(interval > 0.0)) {
    return std::nullopt;
  }
  return (newer->inverse() * *older).log() / interval;
}

struct Described {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

Described describe(const cv::Ptr<cv::ORB>& orb, const cv::Mat& image) {
  Described out;
  orb->detectAndCompute(image, cv::noArray(), out.keypoints, out.descriptors);
  return out;
}

// Cross-checked Hamming matches whose first keypoint, moved by the true motion, lands within
// 3 px of the second.
int correct_matches(const Described& a, const Described& b, const cv::Mat& depth_a,
                    const PinholeCamera& camera, const SE3& b_from_a) {
  if (a.descriptors.empty() || b.descriptors.empty()) {
    return 0;
  }
  cv::BFMatcher matcher(cv::NORM_HAMMING, true);
  std::vector<cv::DMatch> matches;
  matcher.match(a.descriptors, b.descriptors, matches);
  int correct = 0;
  for (const cv::DMatch& match : matches) {
    const cv::Point2f& pa = a.keypoints[static_cast<std::size_t>(match.queryIdx)].pt;
    const cv::Point2f& pb = b.keypoints[static_cast<std::size_t>(match.trainIdx)].pt;
    const float z = depth_a.at<float>(cvRound(pa.y), cvRound(pa.x));
    if (!(z > 0.0F)) {
      continue;
    }
    const Eigen::Vector3d point_a((pa.x - camera.cx()) * z / camera.fx(),
                                  (pa.y - camera.cy()) * z / camera.fy(), z);
    const Eigen::Vector3d point_b = b_from_a * point_a;
    if (point_b.z() <= 0.0) {
      continue;
    }
    const double u = camera.fx() * point_b.x() / point_b.z() + camera.cx();
    const double v = camera.fy() * point_b.y() / point_b.z() + camera.cy();
    if (std::hypot(u - pb.x, v - pb.y) <= 3.0) {
      ++correct;
    }
  }
  return correct;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"deblur_oracle: matches on sharp, blurred and deblurred frame pairs"};
  std::filesystem::path blurred_folder;
  int step = 4;
  int features = 1000;
  app.add_option("--blurred", blurred_folder, "a folder `stillslam blur` wrote")->required();
  app.add_option("--step", step, "every step-th frame pair")->check(CLI::PositiveNumber);
  app.add_option("--features", features, "ORB keypoints per image")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    const std::filesystem::path blur_json = blurred_folder / "blur.json";
    std::ifstream blur_file(blur_json);
    if (!blur_file) {
      throw Error(blur_json, "cannot be read (is this a `stillslam blur` output?)");
    }
    const nlohmann::json blur = nlohmann::json::parse(blur_file);
    const std::filesystem::path source = blur.at("source").get<std::string>();
    const double exposure_ms = blur.at("exposure_ms").get<double>();
    const Settings settings = load_settings(blurred_folder / "orbslam_settings.yaml").settings;
    const PinholeCamera& camera = settings.camera.camera;
    const RgbdDataset blurred = RgbdDataset::open_tum(blurred_folder);
    const RgbdDataset sharp = RgbdDataset::open_tum(source);
    if (!sharp.ground_truth() || sharp.records().size() != blurred.records().size()) {
      throw Error(source, "needs ground truth and as many frames as the blurred copy");
    }
    const Trajectory& truth = *sharp.ground_truth();
    DeblurSettings deblur = settings.enhance;
    deblur.enabled = true;
    deblur.exposure_ms = exposure_ms;
    MotionDeblurrer deblurrer(camera, deblur);
    // The images as `run` reads them (io/image_validation: size, decoding and depth checks).
    const auto read_colour = [&](const std::filesystem::path& file) {
      return read_colour_image(file, camera.width(), camera.height(),
                               settings.camera.colour_order_rgb)
          .bgr;
    };
    const auto read_depth = [&](const std::filesystem::path& file) {
      return read_depth_image(file, camera.width(), camera.height(),
                              settings.depth.depth_map_factor);
    };
    const cv::Ptr<cv::ORB> orb = cv::ORB::create(features);

    std::vector<double> sharp_counts;
    std::vector<double> blurred_counts;
    std::vector<double> deblurred_counts;
    std::vector<double> predicted_counts;
    std::vector<double> last_motion_counts;
    int deblurred_frames = 0;
    int pairs = 0;
    const auto& records = blurred.records();
    for (std::size_t i = 2; i + 1 < records.size(); i += static_cast<std::size_t>(step)) {
      const auto pose_a = pose_at(truth, records[i].timestamp);
      const auto pose_b = pose_at(truth, records[i + 1].timestamp);
      const auto velocity_a = true_velocity(truth, records[i].timestamp);
      const auto velocity_b = true_velocity(truth, records[i + 1].timestamp);
      const auto predicted_a = frame_motion(truth, records, i - 2, i - 1);
      const auto predicted_b = frame_motion(truth, records, i - 1, i);
      const auto last_a = frame_motion(truth, records, i - 1, i);
      const auto last_b = frame_motion(truth, records, i, i + 1);
      if (!pose_a || !pose_b || !velocity_a || !velocity_b || !predicted_a || !predicted_b ||
          !last_a || !last_b) {
        continue;
      }
      const SE3 b_from_a = pose_b->inverse() * *pose_a;
      const cv::Mat depth_a = read_depth(records[i].depth_path);
      const cv::Mat depth_b = read_depth(records[i + 1].depth_path);
      const cv::Mat blurred_a = read_colour(records[i].colour_path);
      const cv::Mat blurred_b = read_colour(records[i + 1].colour_path);
      const DeblurOutcome deblurred_a = deblurrer.enhance(blurred_a, depth_a, velocity_a);
      const DeblurOutcome deblurred_b = deblurrer.enhance(blurred_b, depth_b, velocity_b);
      deblurred_frames += (deblurred_a.enhanced ? 1 : 0) + (deblurred_b.enhanced ? 1 : 0);
      const auto count = [&](const cv::Mat& a, const cv::Mat& b) {
        return static_cast<double>(
            correct_matches(describe(orb, a), describe(orb, b), depth_a, camera, b_from_a));
      };
      sharp_counts.push_back(count(read_colour(sharp.records()[i].colour_path),
                                   read_colour(sharp.records()[i + 1].colour_path)));
      blurred_counts.push_back(count(blurred_a, blurred_b));
      deblurred_counts.push_back(count(deblurred_a.image, deblurred_b.image));
      predicted_counts.push_back(count(deblurrer.enhance(blurred_a, depth_a, predicted_a).image,
                                       deblurrer.enhance(blurred_b, depth_b, predicted_b).image));
      last_motion_counts.push_back(count(deblurrer.enhance(blurred_a, depth_a, last_a).image,
                                         deblurrer.enhance(blurred_b, depth_b, last_b).image));
      ++pairs;
    }
    std::cout << fmt::format(
        "| sequence | pairs | sharp | blurred | deblurred (true motion) | deblurred (constant "
        "velocity, true poses) | deblurred (last frame's motion, true poses) | frames deblurred "
        "(true motion) |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|\n"
        "| {} ({} ms) | {} | {} | {} | {} | {} | {} | {} of {} |\n",
        blurred_folder.filename().string(), exposure_ms, pairs, median(sharp_counts),
        median(blurred_counts), median(deblurred_counts), median(predicted_counts),
        median(last_motion_counts), deblurred_frames, 2 * pairs);
  } catch (const std::exception& error) {
    std::cerr << "deblur_oracle: " << error.what() << '\n';
    return 2;
  }
  return 0;
}
