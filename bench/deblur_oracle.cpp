// Is it the kernel or the deconvolution? On a blurred copy written by `stillslam blur` (whose
// blur the ground truth made), each pair of consecutive frames is matched four ways: the sharp
// original, the blurred copy, the copy deblurred by the motion deblurrer with the ground-truth
// velocity (the kernel the run would draw if its prediction were exact), and with the
// constant-velocity prediction the tracker makes, from the true poses of the two frames before. A
// match counts when its keypoint, lifted with the first frame's depth and moved by the ground-truth
// motion, lands within 3 px of its partner: correct matches per pair, medians over the pairs.
// If the exact kernel does not raise them above the blurred frames', the deconvolution itself
// costs what it should win. A fifth way deblurs with the constant-velocity prediction refined
// blind (Enhance.refineKernel: the tiles' cepstral streaks refit the velocity's rotation), and
// per tile the predicted and the refined streaks are compared with the exposure's true one,
// with the cepstral dips of sharp and blurred tiles (what Enhance.refineMinDip separates).
//
//   deblur_oracle --blurred /tmp/blur_bonn40 [--step 4] [--features 1000] [--min-dip 5]
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "stillslam/enhance/cepstral_streak.hpp"
#include "stillslam/enhance/median_depth.hpp"
#include "stillslam/enhance/motion_blur_kernel.hpp"
#include "stillslam/enhance/motion_deblur.hpp"
#include "stillslam/enhance/streak_velocity.hpp"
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

// How far a straight streak is from the true one: the length difference (pixels) and the
// angle between the two lines (degrees).
struct StreakError {
  double length_px;
  double angle_deg;
};

StreakError streak_error(const Eigen::Vector2d& estimate, const Eigen::Vector2d& truth) {
  const double angle =
      std::abs(std::atan2(estimate.y(), estimate.x()) - std::atan2(truth.y(), truth.x())) * 180.0 /
      3.14159265358979323846;
  const double folded = std::fmod(angle, 180.0);
  return {std::abs(estimate.norm() - truth.norm()), std::min(folded, 180.0 - folded)};
}

// Per tile of frame `image` (the deblurrer's grid, cores only): the exposure's true streak, the
// constant-velocity prediction's and the cepstral refinement of that prediction, compared.
struct TileStreaks {
  std::vector<double> predicted_length_error;
  std::vector<double> predicted_angle_error;
  std::vector<double> refined_length_error;
  std::vector<double> refined_angle_error;
  std::vector<double> sharp_dips;    // the deepest dip near the prediction, sharp tiles
  std::vector<double> blurred_dips;  // ... blurred tiles
  int tiles = 0;
  int refined = 0;
  std::array<int, 4> tiles_by_length{};    // true streaks of 2-4, 4-8, 8-16, 16+ px
  std::array<int, 4> refined_by_length{};  // ... of them refined
  // The velocity refitted to the refined tiles' streaks, judged at every blurred tile.
  std::vector<double> refit_length_error;
  std::vector<double> refit_angle_error;
  int frames_tried = 0;
  int frames_refit = 0;
};

cv::Mat luminance_of(const cv::Mat& image) {
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  cv::Mat luminance;
  grey.convertTo(luminance, CV_32F);
  return luminance;
}

void compare_streaks(const cv::Mat& image, const cv::Mat& sharp, const cv::Mat& depth,
                     const PinholeCamera& camera, const DeblurSettings& settings,
                     const Vector6d& truth, const Vector6d& predicted, TileStreaks& out) {
  const cv::Mat luminance = luminance_of(image);
  const cv::Mat sharp_luminance = luminance_of(sharp);
  StreakSearchSettings any_dip = settings.streak;
  any_dip.min_dip_sigmas = -1e9;
  const int tile_w = (image.cols + settings.tiles_x - 1) / settings.tiles_x;
  const int tile_h = (image.rows + settings.tiles_y - 1) / settings.tiles_y;
  const double exposure_s = settings.exposure_ms * 1e-3;
  std::vector<StreakObservation> observations;
  struct Judged {
    Eigen::Vector2d centre;
    double depth;
    Eigen::Vector2d true_extent;
  };
  std::vector<Judged> judged;
  for (int ty = 0; ty < settings.tiles_y; ++ty) {
    for (int tx = 0; tx < settings.tiles_x; ++tx) {
      const cv::Rect core = cv::Rect(tx * tile_w, ty * tile_h, tile_w, tile_h) &
                            cv::Rect(0, 0, image.cols, image.rows);
      const double z = median_depth(depth, core).value_or(settings.fallback_depth_m);
      const Eigen::Vector2d centre(core.x + core.width / 2.0, core.y + core.height / 2.0);
      const auto kernel = [&](const Vector6d& velocity) {
        return motion_blur_kernel(camera, centre, z, velocity, exposure_s, settings.kernel_samples,
                                  settings.max_kernel_px);
      };
      const MotionBlurKernel true_kernel = kernel(truth);
      const MotionBlurKernel predicted_kernel = kernel(predicted);
      if (true_kernel.length_px < settings.min_kernel_px) {
        continue;
      }
      ++out.tiles;
      const std::size_t bin = true_kernel.length_px < 4.0    ? 0
                              : true_kernel.length_px < 8.0  ? 1
                              : true_kernel.length_px < 16.0 ? 2
                                                             : 3;
      ++out.tiles_by_length[bin];
      const Eigen::Vector2d true_extent = kernel_extent(true_kernel);
      const Eigen::Vector2d predicted_extent = kernel_extent(predicted_kernel);
      const StreakError before = streak_error(predicted_extent, true_extent);
      out.predicted_length_error.push_back(before.length_px);
      out.predicted_angle_error.push_back(before.angle_deg);
      for (const auto& [tile, dips] : {std::pair{luminance(core), &out.blurred_dips},
                                       std::pair{sharp_luminance(core), &out.sharp_dips}}) {
        if (const auto deepest = find_cepstral_streak(tile, predicted_extent, any_dip)) {
          dips->push_back(deepest->dip_sigmas);
        }
      }
      const auto streak = find_cepstral_streak(luminance(core), predicted_extent, settings.streak);
      judged.push_back({centre, z, true_extent});
      if (streak) {
        observations.push_back({centre, z, streak->extent});
        ++out.refined;
        ++out.refined_by_length[bin];
        const StreakError after = streak_error(streak->extent, true_extent);
        out.refined_length_error.push_back(after.length_px);
        out.refined_angle_error.push_back(after.angle_deg);
      }
    }
  }
  if (judged.empty()) {
    return;
  }
  ++out.frames_tried;
  const auto refit = refine_velocity_from_streaks(camera, observations, predicted, exposure_s,
                                                  settings.streak_velocity);
  if (!refit) {
    return;
  }
  ++out.frames_refit;
  for (const Judged& tile : judged) {
    const MotionBlurKernel kernel =
        motion_blur_kernel(camera, tile.centre, tile.depth, *refit, exposure_s,
                           settings.kernel_samples, settings.max_kernel_px);
    const StreakError error = streak_error(kernel_extent(kernel), tile.true_extent);
    out.refit_length_error.push_back(error.length_px);
    out.refit_angle_error.push_back(error.angle_deg);
  }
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
  StreakSearchSettings streak_search;
  app.add_option("--angle-window", streak_search.angle_window_deg,
                 "degrees searched either side of the predicted streak's direction");
  app.add_option("--min-ratio", streak_search.min_length_ratio,
                 "shortest streak searched, relative to the predicted length");
  app.add_option("--max-ratio", streak_search.max_length_ratio,
                 "longest streak searched, relative to the predicted length");
  app.add_option("--min-dip", streak_search.min_dip_sigmas,
                 "the cepstral dip a streak needs, robust standard deviations");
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
    deblur.streak = streak_search;
    MotionDeblurrer deblurrer(camera, deblur);
    DeblurSettings refine = deblur;
    refine.refine_kernel = true;
    MotionDeblurrer refining_deblurrer(camera, refine);
    TileStreaks streaks;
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
    std::vector<double> refined_counts;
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
      refined_counts.push_back(
          count(refining_deblurrer.enhance(blurred_a, depth_a, predicted_a).image,
                refining_deblurrer.enhance(blurred_b, depth_b, predicted_b).image));
      compare_streaks(blurred_a, read_colour(sharp.records()[i].colour_path), depth_a, camera,
                      deblur, *velocity_a, *predicted_a, streaks);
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
    std::cout << fmt::format(
        "deblurred (constant velocity refined by the cepstrum): {} correct matches\n"
        "tiles blurred >= {} px by the exposure's motion: {}; refined: {} ({:.0f} %)\n"
        "streak error against the exposure's, medians: predicted {:.2f} px / {:.1f} deg (all "
        "tiles), refined {:.2f} px / {:.1f} deg (refined tiles)\n",
        median(refined_counts), deblur.min_kernel_px, streaks.tiles, streaks.refined,
        streaks.tiles > 0 ? 100.0 * streaks.refined / streaks.tiles : 0.0,
        median(streaks.predicted_length_error), median(streaks.predicted_angle_error),
        median(streaks.refined_length_error), median(streaks.refined_angle_error));
    const auto quantiles = [](std::vector<double> values) {
      std::sort(values.begin(), values.end());
      const auto at = [&values](double q) {
        return values.empty() ? 0.0 : values[static_cast<std::size_t>(q * (values.size() - 1))];
      };
      return fmt::format("{:.1f} / {:.1f} / {:.1f} / {:.1f}", at(0.1), at(0.5), at(0.9), at(0.99));
    };
    std::cout << fmt::format(
        "deepest dip near the prediction, sigmas, quantiles 10/50/90/99 %: sharp tiles {}, "
        "blurred tiles {}\n",
        quantiles(streaks.sharp_dips), quantiles(streaks.blurred_dips));
    std::cout << fmt::format(
        "tiles by true streak length 2-4 / 4-8 / 8-16 / 16+ px: {} / {} / {} / {}, "
        "refined {} / {} / {} / {}\n",
        streaks.tiles_by_length[0], streaks.tiles_by_length[1], streaks.tiles_by_length[2],
        streaks.tiles_by_length[3], streaks.refined_by_length[0], streaks.refined_by_length[1],
        streaks.refined_by_length[2], streaks.refined_by_length[3]);
    std::cout << fmt::format(
        "frames with a blurred tile: {}, velocity refitted: {}; its streaks at every blurred tile "
        "of those: {:.2f} px / {:.1f} deg\n",
        streaks.frames_tried, streaks.frames_refit, median(streaks.refit_length_error),
        median(streaks.refit_angle_error));
  } catch (const std::exception& error) {
    std::cerr << "deblur_oracle: " << error.what() << '\n';
    return 2;
  }
  return 0;
}
