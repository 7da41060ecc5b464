#pragma once
// A small map for the bundle-adjustment tests: keyframes in a chain looking at landmarks on a
// wavy wall 3 m ahead, measured exactly (RGB-D: pixel, depth, virtual right u), optionally with
// line landmarks between wall points measured by their segments' endpoints; the keyframes after
// the first and every landmark disturbed off their measurements.
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "stillslam/geometry/so3.hpp"
#include "stillslam/map/map.hpp"

namespace stillslam::test {

inline constexpr double kWallBf = 40.0;

inline std::vector<Eigen::Vector3d> wall_points() {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 8; ++j) {
      const double x = -1.2 + 0.25 * i;
      const double y = -0.8 + 0.22 * j;
      points.emplace_back(x, y, 3.0 + 0.2 * std::sin(3.0 * x) + 0.1 * y);
    }
  }
  return points;
}

// Segments between wall points, mostly across the keyframes' sideways sweep (a line along it
// would lie in one plane with every camera centre and have no observable depth).
inline std::vector<LineSegment3d> wall_segments(const std::vector<Eigen::Vector3d>& points) {
  std::vector<LineSegment3d> segments;
  for (int i = 0; i < 10; i += 1) {
    // Column i from its bottom to its top, and a diagonal to the next column but one.
    segments.push_back({points[i * 8 + 0], points[i * 8 + 7]});
    if (i + 2 < 10) {
      segments.push_back({points[i * 8 + 1], points[(i + 2) * 8 + 6]});
    }
  }
  return segments;
}

// A frame at `pose_cw` measuring every point and segment exactly; its terms weigh lambda_p =
// lambda_l = 1.
inline Frame measuring_frame(std::uint64_t id, const SE3& pose_cw,
                             const std::vector<Eigen::Vector3d>& world,
                             const std::shared_ptr<const CameraRig>& rig,
                             const std::vector<LineSegment3d>& segments = {}) {
  FeatureObservations observations;
  for (const Eigen::Vector3d& point : world) {
    const Eigen::Vector3d in_camera = pose_cw * point;
    const Eigen::Vector2d pixel = rig->camera.project(in_camera);
    const cv::KeyPoint keypoint(static_cast<float>(pixel.x()), static_cast<float>(pixel.y()), 31.0F,
                                0.0F, 0.0F, 0);
    observations.features.keypoints.push_back(keypoint);
    observations.features.undistorted.push_back(keypoint.pt);
    observations.depth.push_back(static_cast<float>(in_camera.z()));
    observations.u_right.push_back(static_cast<float>(pixel.x() - kWallBf / in_camera.z()));
  }
  observations.features.descriptors = cv::Mat::zeros(static_cast<int>(world.size()), 32, CV_8U);
  LineFeatures& lines = observations.lines.features;
  for (const LineSegment3d& segment : segments) {
    cv::line_descriptor::KeyLine keyline;
    keyline.octave = 0;  // KeyLine's constructor leaves it unset
    lines.keylines.push_back(keyline);
    lines.segments.push_back(
        {rig->camera.project(pose_cw * segment.start), rig->camera.project(pose_cw * segment.end)});
  }
  lines.descriptors = cv::Mat::zeros(static_cast<int>(segments.size()), 32, CV_8U);
  observations.lines.from_depth.resize(segments.size());
  Frame frame(id, static_cast<double>(id), rig, std::move(observations));
  frame.set_pose(pose_cw);
  frame.term_weights = {1.0, 1.0};
  return frame;
}

struct WallMap {
  Map map;
  std::shared_ptr<CameraRig> rig = std::make_shared<CameraRig>();
  std::vector<Eigen::Vector3d> world = wall_points();
  std::vector<LineSegment3d> segments;
  std::vector<SE3> true_poses;  // T_camera_world of each keyframe
  std::vector<KeyFrame*> keyframes;
  std::vector<MapPoint*> points;
  std::vector<MapLine*> lines;
};

// `keyframes` keyframes in a chain (each the parent of the next) that all see every landmark,
// with the keyframes after the first and every landmark moved off their measurements;
// with_lines adds the wall's segments as line landmarks.
inline std::unique_ptr<WallMap> disturbed_wall_map(bool with_lines = false, int keyframes = 4) {
  auto wall = std::make_unique<WallMap>();
  wall->rig->camera = PinholeCamera(500, 500, 320, 240, 640, 480);
  wall->rig->bf = kWallBf;
  if (with_lines) {
    wall->segments = wall_segments(wall->world);
  }
  for (int k = 0; k < keyframes; ++k) {
    const SE3 pose_wc(so3_exp(Eigen::Vector3d(0.0, 0.03 * k, 0.0)),
                      Eigen::Vector3d(0.15 * k, 0.0, 0.05 * k));
    wall->true_poses.push_back(pose_wc.inverse());
    KeyFrame* keyframe = wall->map.create_keyframe(
        measuring_frame(static_cast<std::uint64_t>(k), wall->true_poses.back(), wall->world,
                        wall->rig, wall->segments));
    if (k > 0) {
      keyframe->change_parent(wall->keyframes.back());
    }
    wall->keyframes.push_back(keyframe);
  }
  for (std::size_t p = 0; p < wall->world.size(); ++p) {
    const double wiggle = 0.03 * std::sin(1.7 * static_cast<double>(p));
    MapPoint* point = wall->map.create_point(
        wall->world[p] + Eigen::Vector3d(wiggle, -wiggle, 2.0 * wiggle), wall->keyframes[0], 0);
    for (KeyFrame* keyframe : wall->keyframes) {
      point->add_observation(keyframe, p);
      keyframe->set_landmark(p, point);
    }
    wall->points.push_back(point);
  }
  for (std::size_t l = 0; l < wall->segments.size(); ++l) {
    const Eigen::Vector3d wiggle(0.02 * std::sin(2.3 * l), 0.02 * std::cos(1.1 * l), 0.03);
    const LineSegment3d& truth = wall->segments[l];
    MapLine* line = wall->map.create_line({truth.start + wiggle, truth.end - 0.5 * wiggle},
                                          wall->keyframes[0], 0);
    for (KeyFrame* keyframe : wall->keyframes) {
      line->add_observation(keyframe, l);
      keyframe->set_line_landmark(l, line);
    }
    wall->lines.push_back(line);
  }
  for (int k = 1; k < keyframes; ++k) {
    const SE3 nudge(so3_exp(Eigen::Vector3d(0.004 * k, -0.003, 0.002)),
                    Eigen::Vector3d(0.02, -0.015 * k, 0.01));
    wall->keyframes[k]->set_pose(nudge * wall->true_poses[k]);
  }
  return wall;
}

// The largest distance of a keyframe from its true position, in metres.
inline double worst_keyframe_error(const WallMap& wall) {
  double worst = 0.0;
  for (std::size_t k = 0; k < wall.keyframes.size(); ++k) {
    const SE3 error = wall.keyframes[k]->pose() * wall.true_poses[k].inverse();
    worst = std::max(worst, error.translation().norm());
  }
  return worst;
}

}  // namespace stillslam::test
