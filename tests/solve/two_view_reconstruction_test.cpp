#include "stillslam/solve/two_view_reconstruction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "synthetic_scene.hpp"

namespace stillslam::solve {
namespace {

using test::SceneRandom;

constexpr double kDegree = std::numbers::pi / 180.0;

struct Scene {
  std::vector<Eigen::Vector3d> points;  // camera 1's frame
  std::vector<Eigen::Vector2d> first;
  std::vector<Eigen::Vector2d> second;
};

// Pixel noise 0.5 px per coordinate in each view: the scores assume sigma = 1 px for the
// distance of a point to its partner's epipolar line (or transfer), which already has twice the
// per-coordinate variance; at 1 px per coordinate a fifth of the true pairs fall outside the
// gates.
// `count` points seen by both views: a general scene (depths 2-6 m) or, with `planar`, points of
// the tilted plane n^T X = 4 m; pixel noise of `noise_px`, and `outliers` pairs whose second
// pixel is anywhere in the image.
Scene make_scene(const PinholeCamera& camera, const SE3& T_c2_c1, int count, bool planar,
                 double noise_px, int outliers, unsigned seed) {
  SceneRandom random(seed);
  const Eigen::Vector3d normal = Eigen::Vector3d(0.0, -0.3, 1.0).normalized();
  Scene scene;
  while (static_cast<int>(scene.points.size()) < count) {
    Eigen::Vector3d point = random.visible_point(camera, SE3());
    if (planar) {
      point *= 4.0 / normal.dot(point);
    }
    const Eigen::Vector3d in_second = T_c2_c1 * point;
    const Eigen::Vector2d seen = camera.project(in_second);
    if (in_second.z() <= 0.0 || !camera.is_inside(seen)) {
      continue;
    }
    scene.points.push_back(point);
    scene.first.push_back(camera.project(point) + random.pixel_noise(noise_px));
    scene.second.push_back(seen + random.pixel_noise(noise_px));
  }
  for (int i = 0; i < outliers; ++i) {
    scene.second[static_cast<std::size_t>(i * 3)] = random.image_pixel(camera);
  }
  return scene;
}

double translation_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDegree;
}

// Whether one hypothesis is the true motion (rotation within 1e-6 rad, direction of t within
// 1e-6 degrees).
template <typename Hypotheses>
bool contains_motion(const Hypotheses& hypotheses, const SE3& truth) {
  for (const MotionHypothesis& h : hypotheses) {
    const SE3 estimate(h.R, h.t);
    if (test::rotation_error_rad(estimate, truth) < 1e-6 &&
        translation_angle_deg(h.t, truth.translation()) < 1e-6) {
      return true;
    }
  }
  return false;
}

TEST(DecomposeHomography, OneOfTheEightHypothesesIsTheTrueMotion) {
  const PinholeCamera camera = test::tum_camera();
  const SE3 motion = test::generic_motion();
  const Eigen::Vector3d normal = Eigen::Vector3d(0.0, -0.3, 1.0).normalized();
  const Eigen::Matrix3d K = camera.intrinsic_matrix_eigen();
  const Eigen::Matrix3d H =
      K * (motion.rotation_matrix() + motion.translation() * normal.transpose() / 4.0) *
      K.inverse();
  const auto hypotheses = decompose_homography(H, K);
  ASSERT_EQ(hypotheses.size(), 8U);
  EXPECT_TRUE(contains_motion(hypotheses, motion));
  // Scaled or negated, H is the same homography.
  EXPECT_TRUE(contains_motion(decompose_homography(-2.5 * H, K), motion));
}

TEST(DecomposeHomography, APureRotationHasNoUniqueDecomposition) {
  const PinholeCamera camera = test::tum_camera();
  const Eigen::Matrix3d K = camera.intrinsic_matrix_eigen();
  const Eigen::Matrix3d H = K * test::generic_motion().rotation_matrix() * K.inverse();
  EXPECT_TRUE(decompose_homography(H, K).empty());
}

TEST(DecomposeEssential, OneOfTheFourHypothesesIsTheTrueMotion) {
  const SE3 motion = test::generic_motion();
  const Eigen::Matrix3d E = hat(motion.translation()) * motion.rotation_matrix();
  const auto hypotheses = decompose_essential(E);
  EXPECT_TRUE(contains_motion(hypotheses, motion));
  for (const MotionHypothesis& h : hypotheses) {
    EXPECT_NEAR(h.R.determinant(), 1.0, 1e-9);
    EXPECT_NEAR(h.t.norm(), 1.0, 1e-12);
  }
}

TEST(CheckMotion, OnlyTheTrueHypothesisPutsThePointsInFrontOfBothCameras) {
  const PinholeCamera camera = test::tum_camera();
  const SE3 motion = test::generic_motion();
  const Scene scene = make_scene(camera, motion, 200, false, 0.0, 0, 3);
  const Eigen::Matrix3d E = hat(motion.translation()) * motion.rotation_matrix();
  const std::vector<bool> use(scene.first.size(), true);
  int winners = 0;
  for (const MotionHypothesis& h : decompose_essential(E)) {
    const HypothesisCheck check = check_motion(h, scene.first, scene.second, use, camera, {});
    if (check.good == 200) {
      ++winners;
      EXPECT_GT(check.parallax_deg, 1.0);
      // Up to the unknown scale |t|, the points are the scene's.
      const double scale = motion.translation().norm();
      for (std::size_t i = 0; i < scene.points.size(); ++i) {
        ASSERT_TRUE(check.points[i].has_value());
        EXPECT_LT((*check.points[i] * scale - scene.points[i]).norm(), 1e-6);
      }
    } else {
      EXPECT_LT(check.good, 100);
    }
  }
  EXPECT_EQ(winners, 1);
}

TEST(ReconstructTwoView, AGeneralSceneIsReconstructedFromTheFundamentalMatrix) {
  const PinholeCamera camera = test::tum_camera();
  const SE3 motion = test::generic_motion();
  const Scene scene = make_scene(camera, motion, 300, false, 0.5, 30, 4);
  const TwoViewReconstruction result = reconstruct_two_view(scene.first, scene.second, camera);
  ASSERT_TRUE(result.success()) << failure_name(result.failure);
  EXPECT_EQ(result.model, TwoViewModel::fundamental);
  EXPECT_LT(result.homography_ratio, 0.45);
  EXPECT_LT(test::rotation_error_rad(result.T_second_first, motion), 0.5 * kDegree);
  EXPECT_LT(translation_angle_deg(result.T_second_first.translation(), motion.translation()), 2.0);
  EXPECT_GT(result.triangulated, 240);  // of the 270 inliers
  // The 30 outliers (every third of the first 90 pairs) are not triangulated.
  int outliers_triangulated = 0;
  for (int i = 0; i < 30; ++i) {
    outliers_triangulated += result.points[static_cast<std::size_t>(i * 3)].has_value() ? 1 : 0;
  }
  EXPECT_LE(outliers_triangulated, 1);
}

TEST(ReconstructTwoView, APlanarSceneIsExplainedByTheHomography) {
  const PinholeCamera camera = test::tum_camera();
  const SE3 motion = test::generic_motion();
  const Scene scene = make_scene(camera, motion, 300, true, 0.5, 0, 5);
  const TwoViewReconstruction result = reconstruct_two_view(scene.first, scene.second, camera);
  EXPECT_EQ(result.model, TwoViewModel::homography);
  EXPECT_GT(result.homography_ratio, 0.45);
  // A plane seen from two views can have two decompositions that put every point in front of
  // both cameras (Faugeras & Lustman 1988): then the initialiser waits for a clearer pair, as
  // ORB-SLAM's does. Otherwise the one it accepts is the true motion.
  // (This plane and motion are such a case: measured, `ambiguous`.)
  if (result.failure == TwoViewFailure::ambiguous) {
    EXPECT_TRUE(result.points.empty());
    return;
  }
  ASSERT_TRUE(result.success()) << failure_name(result.failure);
  EXPECT_LT(test::rotation_error_rad(result.T_second_first, motion), 0.5 * kDegree);
  EXPECT_LT(translation_angle_deg(result.T_second_first.translation(), motion.translation()), 2.0);
}

TEST(ReconstructTwoView, WithoutParallaxNothingIsReconstructed) {
  const PinholeCamera camera = test::tum_camera();
  // A pure rotation, and a 2 mm step in a scene 2-6 m away: no depth can be recovered.
  for (const SE3& motion : {SE3(test::generic_motion().rotation(), Eigen::Vector3d::Zero()),
                            SE3(test::generic_motion().rotation(), Eigen::Vector3d(0.002, 0, 0))}) {
    const Scene scene = make_scene(camera, motion, 300, false, 1.0, 0, 6);
    const TwoViewReconstruction result = reconstruct_two_view(scene.first, scene.second, camera);
    EXPECT_FALSE(result.success());
    EXPECT_TRUE(result.points.empty());
  }
}

TEST(ReconstructTwoView, TooFewPairsIsAFailureNotACrash) {
  const std::vector<Eigen::Vector2d> few{{1, 1}, {2, 5}, {3, 1}};
  const TwoViewReconstruction result = reconstruct_two_view(few, few, test::tum_camera());
  EXPECT_EQ(result.failure, TwoViewFailure::too_few_pairs);
}

TEST(ReconstructTwoView, TheSameInputGivesTheSameResult) {
  const PinholeCamera camera = test::tum_camera();
  const Scene scene = make_scene(camera, test::generic_motion(), 300, false, 0.5, 30, 7);
  const TwoViewReconstruction a = reconstruct_two_view(scene.first, scene.second, camera);
  const TwoViewReconstruction b = reconstruct_two_view(scene.first, scene.second, camera);
  ASSERT_TRUE(a.success());
  EXPECT_EQ(a.T_second_first.matrix3x4(), b.T_second_first.matrix3x4());
  EXPECT_EQ(a.homography_score, b.homography_score);
  EXPECT_EQ(a.fundamental_score, b.fundamental_score);
}

}  // namespace
}  // namespace stillslam::solve
