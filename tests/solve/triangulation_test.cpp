#include "stillslam/solve/triangulation.hpp"

#include <gtest/gtest.h>

#include "synthetic_scene.hpp"

namespace stillslam::solve {
namespace {

using test::SceneRandom;

struct TwoViews {
  PinholeCamera camera = test::tum_camera();
  SE3 T_c1_w;  // first camera at the world origin
  SE3 T_c2_w = test::generic_motion();

  [[nodiscard]] TriangulationView view1(const Eigen::Vector3d& point_world) const {
    return {T_c1_w, camera.project(T_c1_w * point_world), 1.0, 1.0};
  }
  [[nodiscard]] TriangulationView view2(const Eigen::Vector3d& point_world) const {
    return {T_c2_w, camera.project(T_c2_w * point_world), 1.0, 1.0};
  }
};

TEST(Triangulation, RecoversNoiseFreePointsExactly) {
  const TwoViews views;
  SceneRandom random(11);
  int accepted = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d point = random.visible_point(views.camera, views.T_c1_w);
    if ((views.T_c2_w * point).z() <= 0.0) {
      continue;
    }
    const TriangulationResult result =
        triangulate_checked(views.camera, views.view1(point), views.camera, views.view2(point));
    ASSERT_TRUE(result.accepted()) << rejection_name(result.reason);
    EXPECT_EQ(result.reason, TriangulationRejection::accepted);
    EXPECT_LT((*result.point_world - point).norm(), 1e-9);
    ++accepted;
  }
  EXPECT_GT(accepted, 150);
}

TEST(Triangulation, NoisyPixelsGiveNearbyPointsThatPassTheGate) {
  const TwoViews views;
  SceneRandom random(12);
  int accepted = 0;
  double worst_relative_error = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d point = random.visible_point(views.camera, views.T_c1_w);
    TriangulationView first = views.view1(point);
    TriangulationView second = views.view2(point);
    first.pixel += random.pixel_noise(0.5);
    second.pixel += random.pixel_noise(0.5);
    const TriangulationResult result =
        triangulate_checked(views.camera, first, views.camera, second);
    if (result.accepted()) {
      ++accepted;
      const double depth = (views.T_c1_w * point).z();
      worst_relative_error =
          std::max(worst_relative_error, (*result.point_world - point).norm() / depth);
    }
  }
  // 0.5 px noise per axis: |e|^2/sigma^2 ~ 0.25 chi2(2) per view, so the 5.991 gate passes
  // essentially all; depth error at 2-6 m with a 0.37 m baseline stays within a few percent.
  EXPECT_GE(accepted, 195);
  EXPECT_LT(worst_relative_error, 0.05);
}

TEST(Triangulation, CoincidentCamerasHaveNoParallax) {
  const TwoViews views;
  const Eigen::Vector3d point(0.3, -0.2, 4.0);
  const TriangulationView first = views.view1(point);
  TriangulationView same = first;
  const TriangulationResult result = triangulate_checked(views.camera, first, views.camera, same);
  EXPECT_FALSE(result.accepted());
  EXPECT_EQ(result.reason, TriangulationRejection::insufficient_parallax);
  EXPECT_NEAR(result.parallax_cosine, 1.0, 1e-15);

  // A pure rotation also has coincident centres: rays differ, but no baseline exists.
  TriangulationView rotated{
      SE3(so3_exp(Eigen::Vector3d(0.0, 0.2, 0.0)), Eigen::Vector3d::Zero()), {}, 1.0, 1.0};
  rotated.pixel = views.camera.project(rotated.T_camera_world * point);
  EXPECT_EQ(triangulate_checked(views.camera, first, views.camera, rotated).reason,
            TriangulationRejection::insufficient_parallax);
}

TEST(Triangulation, DistantPointWithShortBaselineHasTooLittleParallax) {
  TwoViews views;
  views.T_c2_w = SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-0.01, 0.0, 0.0));
  const Eigen::Vector3d point(0.1, 0.0, 100.0);  // 1 cm baseline at 100 m: 1e-4 rad
  const TriangulationResult result =
      triangulate_checked(views.camera, views.view1(point), views.camera, views.view2(point));
  EXPECT_EQ(result.reason, TriangulationRejection::insufficient_parallax);
  EXPECT_GT(result.parallax_cosine, 0.9998);
}

TEST(Triangulation, ParallelRaysHaveNoLinearSolution) {
  TwoViews views;
  views.T_c2_w = SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-0.5, 0.0, 0.0));
  TriangulationView first{views.T_c1_w, {views.camera.cx(), views.camera.cy()}, 1.0, 1.0};
  TriangulationView second{views.T_c2_w, {views.camera.cx(), views.camera.cy()}, 1.0, 1.0};
  EXPECT_FALSE(triangulate_linear(views.camera, first, views.camera, second).has_value());
}

TEST(Triangulation, PointsBehindEitherCameraAreRejected) {
  TwoViews views;
  views.T_c2_w = SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-0.5, 0.0, 0.0));
  const Eigen::Vector3d behind_both(0.2, 0.1, -3.0);
  EXPECT_EQ(triangulate_checked(views.camera, views.view1(behind_both), views.camera,
                                views.view2(behind_both))
                .reason,
            TriangulationRejection::behind_first_camera);

  // Second camera 4 m ahead, looking the same way: a point at 3 m is behind it.
  views.T_c2_w = SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.0, 0.0, -4.0));
  const Eigen::Vector3d between(0.2, 0.1, 3.0);
  EXPECT_EQ(
      triangulate_checked(views.camera, views.view1(between), views.camera, views.view2(between))
          .reason,
      TriangulationRejection::behind_second_camera);
}

TEST(Triangulation, ReprojectionGateUsesEachViewsSigma) {
  TwoViews views;
  // Pure sideways motion: epipolar lines are image rows, so a vertical shift is pure error.
  views.T_c2_w = SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-0.5, 0.0, 0.0));
  const Eigen::Vector3d point(0.2, 0.1, 3.0);
  TriangulationView first = views.view1(point);
  TriangulationView second = views.view2(point);
  second.pixel.y() += 12.0;  // split between the views, ~6 px each, above sqrt(5.991) = 2.45
  EXPECT_EQ(triangulate_checked(views.camera, first, views.camera, second).reason,
            TriangulationRejection::reprojection_first);

  first.sigma2 = test::octave_sigma2(7);  // 12.8: the first view's gate is now 8.8 px
  first.octave_scale = std::pow(1.2, 7);
  second.octave_scale = first.octave_scale;
  EXPECT_EQ(triangulate_checked(views.camera, first, views.camera, second).reason,
            TriangulationRejection::reprojection_second);

  second.sigma2 = first.sigma2;
  EXPECT_TRUE(triangulate_checked(views.camera, first, views.camera, second).accepted());
}

TEST(Triangulation, DistancesMustAgreeWithTheOctaves) {
  const TwoViews views;
  const Eigen::Vector3d point(0.3, -0.1, 4.0);
  TriangulationView first = views.view1(point);
  TriangulationView second = views.view2(point);
  const double distance_ratio = (point - views.T_c2_w.inverse().translation()).norm() /
                                (point - views.T_c1_w.inverse().translation()).norm();
  ASSERT_NEAR(distance_ratio, 1.0, 0.15);  // similar distances: similar octaves expected

  first.octave_scale = 1.2;  // one octave apart is fine (factor 1.8)
  EXPECT_TRUE(triangulate_checked(views.camera, first, views.camera, second).accepted());

  first.octave_scale = std::pow(1.2, 4);  // 2.07: the point would have to be 2x closer to view 1
  EXPECT_EQ(triangulate_checked(views.camera, first, views.camera, second).reason,
            TriangulationRejection::scale_inconsistent);

  TriangulationSettings unchecked;
  unchecked.check_scale_consistency = false;
  EXPECT_TRUE(triangulate_checked(views.camera, first, views.camera, second, unchecked).accepted());
}

TEST(Triangulation, EveryReasonHasAName) {
  EXPECT_EQ(rejection_name(TriangulationRejection::accepted), "accepted");
  EXPECT_EQ(rejection_name(TriangulationRejection::scale_inconsistent), "scale_inconsistent");
  EXPECT_EQ(rejection_name(TriangulationRejection::insufficient_parallax), "insufficient_parallax");
}

}  // namespace
}  // namespace stillslam::solve
