// 3-D lines from image segments: from a synthetic depth image (a wall through a known line,
// with sensor noise, holes and a quarter of the samples on a foreground occluder) and from two
// views by plane intersection.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include <opencv2/imgproc.hpp>

#include "stillslam/solve/line_triangulation.hpp"

namespace stillslam::solve {
namespace {

PinholeCamera test_camera() {
  return PinholeCamera(525.0, 525.0, 319.5, 239.5, 640, 480);
}

// Depth of the plane n . X = d along each pixel's ray (camera frame).
cv::Mat plane_depth(const PinholeCamera& camera, const Eigen::Vector3d& normal, double offset) {
  cv::Mat depth(camera.height(), camera.width(), CV_32FC1);
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const Eigen::Vector3d ray = camera.unproject(Eigen::Vector2d(x, y), 1.0);
      depth.at<float>(y, x) = static_cast<float>(offset / normal.dot(ray));
    }
  }
  return depth;
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized()))));
}

TEST(LineFromDepth, RecoversAKnownLineDespiteNoiseHolesAndAnOccluder) {
  const PinholeCamera camera = test_camera();
  const Eigen::Vector3d start(-0.6, -0.3, 2.0);
  const Eigen::Vector3d end(0.5, 0.35, 2.6);
  // A wall containing the line (its normal is orthogonal to the line's direction).
  const Eigen::Vector3d direction = (end - start).normalized();
  const Eigen::Vector3d normal = direction.cross(Eigen::Vector3d::UnitY()).normalized();
  cv::Mat depth = plane_depth(camera, normal, normal.dot(start));
  // Kinect-like noise (sigma 1.5 mm z^2), holes, and a foreground occluder: a band of depth
  // 0.8 m over a quarter of the segment, then random wrong readings.
  std::mt19937 rng(11);
  std::normal_distribution<float> noise(0.0F, 1.0F);
  std::uniform_real_distribution<float> uniform(0.0F, 1.0F);
  const Segment2d segment{camera.project(start), camera.project(end)};
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      float& z = depth.at<float>(y, x);
      z += 0.0015F * z * z * noise(rng);
      const float roll = uniform(rng);
      if (roll < 0.05F) {
        z = 0.0F;
      } else if (roll < 0.10F) {
        z = 0.5F + 4.0F * uniform(rng);
      }
    }
  }
  const Eigen::Vector2d occluder_from = segment.start + 0.55 * (segment.end - segment.start);
  const Eigen::Vector2d occluder_to = segment.start + 0.80 * (segment.end - segment.start);
  for (double t = 0.0; t <= 1.0; t += 0.002) {
    const Eigen::Vector2d p = occluder_from + t * (occluder_to - occluder_from);
    cv::circle(depth, cv::Point(static_cast<int>(p.x()), static_cast<int>(p.y())), 4,
               cv::Scalar(0.8), cv::FILLED);
  }

  const auto result = line_from_depth(segment, depth, camera);
  ASSERT_TRUE(result.has_value());
  EXPECT_GT(result->samples, 100);
  // About a quarter occluded and a tenth wrong or missing: two thirds inliers or so.
  EXPECT_LT(result->inliers, static_cast<int>(0.8 * result->samples));
  EXPECT_GT(result->inliers, static_cast<int>(0.55 * result->samples));
  EXPECT_LT(angle_between(result->segment.end - result->segment.start, end - start),
            0.5 * std::numbers::pi / 180.0);
  EXPECT_LT((result->segment.start - start).norm(), 0.01);
  EXPECT_LT((result->segment.end - end).norm(), 0.01);
  EXPECT_LT(result->segment.line().distance_to(0.5 * (start + end)), 0.005);
}

TEST(LineFromDepth, RefusesASegmentWithoutEnoughConsistentDepth) {
  const PinholeCamera camera = test_camera();
  cv::Mat depth(camera.height(), camera.width(), CV_32FC1, cv::Scalar(0.0));
  const Segment2d segment{Eigen::Vector2d(100, 100), Eigen::Vector2d(300, 150)};
  EXPECT_FALSE(line_from_depth(segment, depth, camera).has_value());  // no readings at all
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> uniform(0.5F, 4.5F);
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      depth.at<float>(y, x) = uniform(rng);  // random depth: no line in it
    }
  }
  EXPECT_FALSE(line_from_depth(segment, depth, camera).has_value());
}

TEST(TriangulateLine, TwoViewsRecoverTheLineAndItsEndpoints) {
  const PinholeCamera camera = test_camera();
  const Eigen::Vector3d start(-0.4, 0.3, 3.0);
  const Eigen::Vector3d end(0.7, -0.2, 3.8);
  const SE3 T_c1_w(so3_exp(Eigen::Vector3d(0.02, -0.05, 0.01)), Eigen::Vector3d(0.05, 0.0, 0.1));
  // A 32 cm baseline mostly across the line: the two back-projected planes meet at 5.5 deg.
  const SE3 T_c2_w(so3_exp(Eigen::Vector3d(-0.03, 0.08, 0.02)), Eigen::Vector3d(0.1, -0.3, 0.1));
  const auto project = [&camera](const SE3& T, const Eigen::Vector3d& p) {
    return camera.project(T * p);
  };
  // View 2 sees a different stretch of the same line: only its direction matters there.
  const Eigen::Vector3d other_start = start + 0.2 * (end - start);
  const Eigen::Vector3d other_end = start + 1.3 * (end - start);
  const Segment2d segment1{project(T_c1_w, start), project(T_c1_w, end)};
  const Segment2d segment2{project(T_c2_w, other_start), project(T_c2_w, other_end)};
  const auto result = triangulate_line(camera, T_c1_w, segment1, T_c2_w, segment2);
  ASSERT_TRUE(result.has_value());
  EXPECT_LT((result->start - start).norm(), 1e-6);
  EXPECT_LT((result->end - end).norm(), 1e-6);
}

TEST(TriangulateLine, RefusesPlanesThatCoincide) {
  // Moving along the line itself leaves its back-projected plane unchanged: no depth.
  const PinholeCamera camera = test_camera();
  const Eigen::Vector3d start(-0.4, 0.3, 3.0);
  const Eigen::Vector3d end(0.7, -0.2, 3.8);
  const SE3 T_c1_w;
  const SE3 T_c2_w(Eigen::Quaterniond::Identity(), -0.2 * (end - start).normalized());
  const Segment2d segment1{camera.project(T_c1_w * start), camera.project(T_c1_w * end)};
  const Segment2d segment2{camera.project(T_c2_w * start), camera.project(T_c2_w * end)};
  EXPECT_FALSE(triangulate_line(camera, T_c1_w, segment1, T_c2_w, segment2).has_value());
}

}  // namespace
}  // namespace stillslam::solve
