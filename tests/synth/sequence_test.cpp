// Behaviour of the rendered sequences: determinism, exact geometry, masks, ground-truth
// convention, texture quality for ORB and the camera path's guarantees.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stillslam/synth/synthetic_sequence.hpp"
#include "synth_test_support.hpp"

namespace stillslam::synth {
namespace {

using fixtures::back_project;
using fixtures::cached_sequence;
using fixtures::geometry_settings;
using fixtures::quantisation_tolerance;
using fixtures::small_settings;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::vector<std::uint8_t> png(const cv::Mat& image) {
  std::vector<std::uint8_t> bytes;
  cv::imencode(".png", image, bytes);
  return bytes;
}

TEST(SyntheticSequence, SameSeedGivesByteIdenticalImagesAndOtherSeedsDiffer) {
  SynthSettings settings = small_settings(SynthScenario::dynamic, 40, 5, 160, 120);
  settings.texel_size = 0.006;  // coarser textures build faster; determinism is the same
  const SyntheticSequence first(settings);
  const SyntheticSequence second(settings);
  SynthSettings other_settings = settings;
  other_settings.seed = 6;
  const SyntheticSequence other(other_settings);
  for (const std::size_t frame : {0U, 17U, 39U}) {
    const SynthFrame a = first.render(frame);
    const SynthFrame b = second.render(frame);
    const SynthFrame c = other.render(frame);
    EXPECT_EQ(png(a.colour), png(b.colour)) << "frame " << frame;
    EXPECT_EQ(png(a.depth), png(b.depth)) << "frame " << frame;
    EXPECT_EQ(png(a.mask), png(b.mask)) << "frame " << frame;
    EXPECT_NE(png(a.colour), png(c.colour)) << "frame " << frame;
    EXPECT_NE(png(a.depth), png(c.depth)) << "frame " << frame;
    EXPECT_TRUE(first.pose(frame).matrix().isApprox(second.pose(frame).matrix(), 0.0));
  }
}

TEST(SyntheticSequence, ImagesHaveTheDocumentedTypesAndEveryPixelHasDepth) {
  const auto& sequence = cached_sequence(geometry_settings(SynthScenario::static_scene));
  const SynthFrame frame = sequence.render(100);
  EXPECT_EQ(frame.colour.type(), CV_8UC3);
  EXPECT_EQ(frame.depth.type(), CV_16UC1);
  EXPECT_EQ(frame.mask.type(), CV_8UC1);
  EXPECT_EQ(frame.colour.size(), cv::Size(320, 240));
  // A closed room without noise: every ray hits something within max_depth.
  EXPECT_EQ(cv::countNonZero(frame.depth), 320 * 240);
}

// Every valid depth pixel, back-projected with the intrinsics and the ground-truth pose, lands
// on a surface of the scene, within the 16-bit quantisation.
TEST(SyntheticSequence, BackProjectedDepthLiesOnTheSceneSurfaces) {
  for (const auto scenario : {SynthScenario::static_scene, SynthScenario::dynamic}) {
    const auto& sequence = cached_sequence(geometry_settings(scenario));
    for (const std::size_t frame : {0U, 250U, 611U, 899U}) {
      const SynthFrame images = sequence.render(frame);
      const double time = sequence.time_of(frame);
      int checked = 0;
      for (int v = 0; v < images.depth.rows; v += 3) {
        for (int u = 0; u < images.depth.cols; u += 3) {
          const auto raw = images.depth.at<std::uint16_t>(v, u);
          ASSERT_GT(raw, 0);
          const Eigen::Vector3d point = back_project(sequence, frame, u, v, raw);
          ASSERT_LE(sequence.scene().distance_to_surface(point, time),
                    quantisation_tolerance(sequence.settings(), u, v))
              << "frame " << frame << " pixel " << u << "," << v;
          ++checked;
        }
      }
      EXPECT_GT(checked, 8000);
    }
  }
}

// A pixel is marked dynamic exactly when what it sees is a moving object's surface.
TEST(SyntheticSequence, MasksMarkExactlyThePixelsOnMovingObjects) {
  const auto& sequence = cached_sequence(geometry_settings(SynthScenario::dynamic));
  int frames_with_movers = 0;
  for (std::size_t frame = 0; frame < sequence.size(); frame += 45) {
    const SynthFrame images = sequence.render(frame);
    const double time = sequence.time_of(frame);
    int moving = 0;
    for (int v = 0; v < images.depth.rows; v += 2) {
      for (int u = 0; u < images.depth.cols; u += 2) {
        const Eigen::Vector3d point =
            back_project(sequence, frame, u, v, images.depth.at<std::uint16_t>(v, u));
        const double tolerance = quantisation_tolerance(sequence.settings(), u, v);
        const double to_moving =
            sequence.scene().distance_to_surface(point, time, SurfaceFilter::dynamic_only);
        const double to_static =
            sequence.scene().distance_to_surface(point, time, SurfaceFilter::static_only);
        const auto label = images.mask.at<std::uint8_t>(v, u);
        ASSERT_TRUE(label == 0 || label == 255);
        if (label == 255) {
          ASSERT_LE(to_moving, tolerance) << "frame " << frame << " pixel " << u << "," << v;
          ++moving;
        } else {
          ASSERT_LE(to_static, tolerance) << "frame " << frame << " pixel " << u << "," << v;
        }
      }
    }
    frames_with_movers += moving > 0 ? 1 : 0;
  }
  // The movers walk across the views the camera sweeps, so many frames see one.
  EXPECT_GE(frames_with_movers, 5);
}

TEST(SyntheticSequence, StaticAndLoopScenariosHaveEmptyMasks) {
  for (const auto scenario : {SynthScenario::static_scene, SynthScenario::loop}) {
    const auto& sequence = cached_sequence(geometry_settings(scenario));
    EXPECT_FALSE(sequence.scene().has_dynamic_solids());
    for (std::size_t frame = 0; frame < sequence.size(); frame += 150) {
      EXPECT_EQ(cv::countNonZero(sequence.render(frame).mask), 0) << "frame " << frame;
    }
  }
}

// Fraction of static pixels of frame k whose depth, moved into frame k + gap with the ground
// truth read as `T_world_camera` (or as its inverse), agrees with frame k+1's depth there. Inverse
// depth is affine across a plane in the image, so interpolating it bilinearly is exact on planar
// surfaces.
double reprojection_agreement(const SyntheticSequence& sequence, std::size_t frame, std::size_t gap,
                              bool invert_poses) {
  const SynthSettings& s = sequence.settings();
  const SynthFrame current = sequence.render(frame);
  const SynthFrame next = sequence.render(frame + gap);
  SE3 T_world_current = sequence.pose(frame);
  SE3 T_world_next = sequence.pose(frame + gap);
  if (invert_poses) {
    T_world_current = T_world_current.inverse();
    T_world_next = T_world_next.inverse();
  }
  const SE3 T_next_current = T_world_next.inverse() * T_world_current;
  int tested = 0;
  int agreeing = 0;
  for (int v = 0; v < current.depth.rows; v += 2) {
    for (int u = 0; u < current.depth.cols; u += 2) {
      if (current.mask.at<std::uint8_t>(v, u) != 0) {
        continue;
      }
      const double z = current.depth.at<std::uint16_t>(v, u) / s.depth_factor;
      const Eigen::Vector3d p =
          T_next_current * Eigen::Vector3d((u - s.cx) * z / s.fx, (v - s.cy) * z / s.fy, z);
      if (p.z() <= 0.1) {
        continue;
      }
      const double x = s.fx * p.x() / p.z() + s.cx;
      const double y = s.fy * p.y() / p.z() + s.cy;
      const int x0 = static_cast<int>(std::floor(x));
      const int y0 = static_cast<int>(std::floor(y));
      if (x0 < 0 || y0 < 0 || x0 + 1 >= s.width || y0 + 1 >= s.height) {
        continue;
      }
      double inverse_depth = 0.0;
      bool usable = true;
      for (const int dy : {0, 1}) {
        for (const int dx : {0, 1}) {
          const auto raw = next.depth.at<std::uint16_t>(y0 + dy, x0 + dx);
          usable = usable && raw > 0 && next.mask.at<std::uint8_t>(y0 + dy, x0 + dx) == 0;
          const double weight =
              (dx != 0 ? x - x0 : 1.0 - (x - x0)) * (dy != 0 ? y - y0 : 1.0 - (y - y0));
          inverse_depth += raw > 0 ? weight * s.depth_factor / raw : 0.0;
        }
      }
      if (!usable) {
        continue;
      }
      ++tested;
      // Two quantisation steps plus a little for creases inside the 2x2 neighbourhood.
      agreeing += std::abs(1.0 / inverse_depth - p.z()) <= 0.002 ? 1 : 0;
    }
  }
  return tested > 0 ? static_cast<double>(agreeing) / tested : 0.0;
}

TEST(SyntheticSequence, ConsecutiveFramesAgreeUnderTheCameraToWorldGroundTruth) {
  for (const auto scenario : {SynthScenario::dynamic, SynthScenario::loop}) {
    const auto& sequence = cached_sequence(geometry_settings(scenario));
    for (const std::size_t frame : {10U, 400U, 780U}) {
      EXPECT_GE(reprojection_agreement(sequence, frame, 1, false), 0.97)
          << to_string(scenario) << " frame " << frame;
      EXPECT_GE(reprojection_agreement(sequence, frame, 6, false), 0.95)
          << to_string(scenario) << " frame " << frame << " and 0.2 s later";
      // Read as world-to-camera instead, the same poses do not explain the images.
      EXPECT_LT(reprojection_agreement(sequence, frame, 6, true), 0.5)
          << to_string(scenario) << " frame " << frame;
    }
  }
}

TEST(CameraPath, StaysInFreeSpaceAndMovesLikeAHandHeldCamera) {
  for (const auto scenario :
       {SynthScenario::static_scene, SynthScenario::dynamic, SynthScenario::loop}) {
    for (const std::uint64_t seed : {1U, 2U, 3U, 4U}) {
      SynthSettings settings;
      settings.scenario = scenario;
      settings.seed = seed;
      settings.texel_size = 0.05;  // the path does not depend on the textures
      const Scene scene = Scene::build(settings.with_image_size(16, 12));
      const CameraPath path(settings, scene.layout());
      double distance = 0.0;
      double angle = 0.0;
      double worst_clearance = 1e9;
      double fastest_turn = 0.0;
      const double step = 1.0 / settings.fps;
      for (int frame = 0; frame + 1 < settings.frames; ++frame) {
        const SE3 a = path.pose_at(frame * step);
        const SE3 b = path.pose_at((frame + 1) * step);
        worst_clearance = std::min(worst_clearance, scene.clearance(a.translation(), frame * step));
        distance += (b.translation() - a.translation()).norm();
        const double turn = (a.inverse() * b).rotation_angle();
        angle += turn;
        fastest_turn = std::max(fastest_turn, turn / step);
      }
      const double duration = settings.duration();
      const std::string label = std::string(to_string(scenario)) + " seed " + std::to_string(seed);
      EXPECT_GE(worst_clearance, 0.45) << label;
      EXPECT_GT(distance / duration, 0.1) << label << " m/s";
      EXPECT_LT(distance / duration, 0.45) << label << " m/s";
      EXPECT_GT(angle / duration * kRadToDeg, 10.0) << label << " deg/s";
      EXPECT_LT(angle / duration * kRadToDeg, 35.0) << label << " deg/s";
      EXPECT_LT(fastest_turn * kRadToDeg, 60.0) << label << " deg/s";
    }
  }
}

TEST(CrowdScenario, AddsThreePeopleCrossingInFrontOfTheCameraToTheDynamicMovers) {
  SynthSettings dynamic;
  dynamic.texel_size = 0.05;  // the solids do not depend on the textures
  SynthSettings crowd = dynamic;
  crowd.scenario = SynthScenario::crowd;
  const Scene dynamic_scene = Scene::build(dynamic.with_image_size(16, 12));
  const Scene crowd_scene = Scene::build(crowd.with_image_size(16, 12));
  const auto movers = [](const Scene& scene) {
    std::vector<const Solid*> found;
    for (const Solid& solid : scene.solids()) {
      if (solid.dynamic) {
        found.push_back(&solid);
      }
    }
    return found;
  };
  const auto dynamic_movers = movers(dynamic_scene);
  const auto crowd_movers = movers(crowd_scene);
  ASSERT_EQ(crowd_movers.size(), dynamic_movers.size() + 3);
  for (std::size_t index = 0; index < dynamic_movers.size(); ++index) {
    EXPECT_EQ(crowd_movers[index]->name, dynamic_movers[index]->name);
    EXPECT_TRUE(crowd_movers[index]->motion.pose_at(2.5).matrix().isApprox(
        dynamic_movers[index]->motion.pose_at(2.5).matrix()));
  }
  // The crossers walk along x between the camera's region and the boxes: they come close to
  // the camera (closer than the other scenarios' 0.45 m) but never into it.
  const CameraPath path(crowd, crowd_scene.layout());
  double worst_clearance = 1e9;
  double closest_crosser = 1e9;
  for (int frame = 0; frame < crowd.frames; ++frame) {
    const double time = frame / crowd.fps;
    const Eigen::Vector3d camera = path.pose_at(time).translation();
    worst_clearance = std::min(worst_clearance, crowd_scene.clearance(camera, time));
    for (std::size_t index = dynamic_movers.size(); index < crowd_movers.size(); ++index) {
      const Eigen::Vector3d local = crowd_movers[index]->motion.pose_at(time).inverse() * camera;
      closest_crosser =
          std::min(closest_crosser, crowd_movers[index]->local_signed_distance(local));
    }
  }
  EXPECT_GE(worst_clearance, 0.2);
  EXPECT_LT(closest_crosser, 0.6);
}

TEST(SyntheticSequence, ViewsSeeSurfacesAtKinectDistances) {
  for (const auto scenario :
       {SynthScenario::static_scene, SynthScenario::dynamic, SynthScenario::loop}) {
    const auto& sequence = cached_sequence(geometry_settings(scenario));
    for (std::size_t frame = 0; frame < sequence.size(); frame += 60) {
      const SynthFrame images = sequence.render(frame);
      std::vector<std::uint16_t> depths(images.depth.begin<std::uint16_t>(),
                                        images.depth.end<std::uint16_t>());
      std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
      const double median = depths[depths.size() / 2] / sequence.settings().depth_factor;
      EXPECT_GE(median, 0.5) << to_string(scenario) << " frame " << frame;
      EXPECT_LE(median, 4.0) << to_string(scenario) << " frame " << frame;
    }
  }
}

TEST(LoopScenario, EndRevisitsTheStartAfterGoingAroundTheRoom) {
  for (const std::uint64_t seed : {1U, 2U, 3U}) {
    SynthSettings settings;
    settings.scenario = SynthScenario::loop;
    settings.seed = seed;
    settings.texel_size = 0.05;  // the path does not depend on the textures
    const Scene scene = Scene::build(settings.with_image_size(16, 12));
    const CameraPath path(settings, scene.layout());
    const double step = 1.0 / settings.fps;
    const double last = (settings.frames - 1) * step;
    const SE3 first_pose = path.pose_at(0.0);
    const SE3 closing = first_pose.inverse() * path.pose_at(last);
    EXPECT_LT(closing.translation().norm(), 0.3) << "seed " << seed;
    EXPECT_LT(closing.rotation_angle() * kRadToDeg, 20.0) << "seed " << seed;
    EXPECT_GT(closing.translation().norm() + closing.rotation_angle(), 0.01)
        << "the loop does not close exactly: a loop closer has a real correction to make";
    // Every frame of the last two seconds sees what a frame of the first two seconds saw:
    // optical axes within 25 deg (of a 62 x 49 deg field of view) from within 0.3 m.
    for (double end_time = last - 2.0; end_time <= last; end_time += step) {
      const SE3 end = path.pose_at(end_time);
      bool revisited = false;
      for (double start_time = 0.0; start_time <= 2.0 && !revisited; start_time += step) {
        const SE3 start = path.pose_at(start_time);
        const double axes = std::acos(std::clamp(
            start.rotation_matrix().col(2).dot(end.rotation_matrix().col(2)), -1.0, 1.0));
        revisited =
            axes * kRadToDeg < 25.0 && (start.translation() - end.translation()).norm() < 0.3;
      }
      EXPECT_TRUE(revisited) << "seed " << seed << " time " << end_time;
    }
    // Half-way round the camera looks the other way across the room.
    const SE3 half_way = path.pose_at(0.5 * last);
    EXPECT_GT((first_pose.inverse() * half_way).rotation_angle() * kRadToDeg, 120.0);
    EXPECT_GT((half_way.translation() - first_pose.translation()).norm(), 0.6);
  }
}

TEST(LoopScenario, RevisitGoesRoundAgainOverTheStart) {
  SynthSettings again;
  again.scenario = SynthScenario::loop;
  again.frames = 360;
  again.loop_revisit = 0.5;
  again.texel_size = 0.05;  // the path does not depend on the textures
  const Scene scene = Scene::build(again.with_image_size(16, 12));
  const CameraPath revisiting(again, scene.layout());
  // The frames make one and a half revolutions: the last third retraces the first.
  const double revolution = again.duration() / 1.5;
  for (double time = 0.0; time < 0.5 * revolution; time += 0.25) {
    const SE3 start = revisiting.pose_at(time);
    const SE3 revisit = revisiting.pose_at(time + revolution);
    const SE3 difference = start.inverse() * revisit;
    // Only the per-revolution drift (0.1 m, 0.1 rad) and the tremor separate the two passes.
    EXPECT_LT(difference.translation().norm(), 0.15) << "time " << time;
    EXPECT_LT(difference.rotation_angle() * kRadToDeg, 10.0) << "time " << time;
    EXPECT_GT(difference.translation().norm() + difference.rotation_angle(), 0.005)
        << "the second pass is not an exact copy: a loop closer has a real correction to make";
  }
  // The revolution is shorter, the room the same: half of one in, the camera looks back.
  const SE3 half_way = revisiting.pose_at(0.5 * revolution);
  EXPECT_GT((revisiting.pose_at(0.0).inverse() * half_way).rotation_angle() * kRadToDeg, 120.0);
  // The longest revisit, a second revolution with twice the drift, still keeps clear of every
  // surface as the plain loop does.
  for (const std::uint64_t seed : {1U, 2U, 3U, 4U}) {
    SynthSettings twice = again;
    twice.seed = seed;
    twice.loop_revisit = 1.0;
    const Scene room = Scene::build(twice.with_image_size(16, 12));
    const CameraPath path(twice, room.layout());
    double worst_clearance = 1e9;
    for (int frame = 0; frame < twice.frames; ++frame) {
      const double time = frame / twice.fps;
      worst_clearance =
          std::min(worst_clearance, room.clearance(path.pose_at(time).translation(), time));
    }
    EXPECT_GE(worst_clearance, 0.45) << "seed " << seed;
  }
}

TEST(DepthNoise, IsKinectLikeAndOffByDefault) {
  SynthSettings settings = small_settings(SynthScenario::static_scene, 50, 3, 160, 120);
  settings.texel_size = 0.006;  // coarser textures build faster; depth is unaffected
  const SyntheticSequence exact(settings);
  settings.depth_noise.enabled = true;
  const SyntheticSequence noisy(settings);
  const SynthFrame a = exact.render(20);
  const SynthFrame b = noisy.render(20);
  EXPECT_EQ(png(a.colour), png(b.colour)) << "noise affects depth only";
  double sum_squared_relative = 0.0;
  int compared = 0;
  int differing = 0;
  for (int v = 0; v < a.depth.rows; ++v) {
    for (int u = 0; u < a.depth.cols; ++u) {
      const double z = a.depth.at<std::uint16_t>(v, u) / settings.depth_factor;
      const double reading = b.depth.at<std::uint16_t>(v, u) / settings.depth_factor;
      if (reading == 0.0) {
        continue;  // dropout
      }
      ++compared;
      differing += reading != z ? 1 : 0;
      // sigma(z) = 1.2 mm + 1.9 mm (z - 0.4)^2 plus quantisation of up to z^2 / 43.5 / 16.
      const double bound = 6.0 * (0.0012 + 0.0019 * (z - 0.4) * (z - 0.4)) + z * z / 43.5 / 16;
      EXPECT_LE(std::abs(reading - z), bound) << u << "," << v;
      sum_squared_relative += std::pow((reading - z) / z, 2);
    }
  }
  EXPECT_GT(compared, a.depth.rows * a.depth.cols * 9 / 10);
  EXPECT_GT(differing, compared / 2);
  EXPECT_GT(std::sqrt(sum_squared_relative / compared), 1e-3);
  // Same seed, same noise.
  EXPECT_EQ(png(b.depth), png(noisy.render(20).depth));
}

}  // namespace
}  // namespace stillslam::synth
