#include "stillslam/solve/rigid_ransac.hpp"

#include <gtest/gtest.h>

#include "solve/point_pair_scene.hpp"

namespace stillslam::solve {
namespace {

using test::make_scene;
using test::PairScene;

Sim3 loop_transform(double scale) {
  return Sim3(scale,
              SE3(so3_exp(Eigen::Vector3d(0.02, 0.15, -0.05)), Eigen::Vector3d(-0.3, 0.05, 0.2)));
}

double translation_error(const Sim3& a, const Sim3& b) {
  return (a.translation() - b.translation()).norm();
}

double rotation_error(const Sim3& a, const Sim3& b) {
  return (a.rigid().inverse() * b.rigid()).rotation_angle();
}

TEST(RigidRansac, RecoversAnExactRigidTransform) {
  const PinholeCamera camera = test::tum_camera();
  const Sim3 truth = loop_transform(1.0);
  const PairScene scene = make_scene(camera, truth, 80, 0.0, 0.0, 41);
  const RigidResult result = estimate_transform_ransac(scene.pairs, camera, camera);
  ASSERT_TRUE(result.valid);
  EXPECT_EQ(result.inlier_count, 80);
  EXPECT_EQ(result.S_a_b.scale(), 1.0);
  EXPECT_LT(rotation_error(result.S_a_b, truth), 1e-9);
  EXPECT_LT(translation_error(result.S_a_b, truth), 1e-9);
}

TEST(RigidRansac, RecoversAnExactSimilarity) {
  const PinholeCamera camera = test::tum_camera();
  const Sim3 truth = loop_transform(1.7);
  const PairScene scene = make_scene(camera, truth, 80, 0.0, 0.0, 42);
  RigidSettings sim3;
  sim3.estimate_scale = true;
  const RigidResult result = estimate_transform_ransac(scene.pairs, camera, camera, sim3);
  ASSERT_TRUE(result.valid);
  EXPECT_EQ(result.inlier_count, 80);
  EXPECT_NEAR(result.S_a_b.scale(), 1.7, 1e-9);
  EXPECT_LT(rotation_error(result.S_a_b, truth), 1e-9);
  EXPECT_LT(translation_error(result.S_a_b, truth), 1e-9);

  // With the scale fixed to 1, a 1.7x scale change leaves too few points inside the gate.
  EXPECT_FALSE(estimate_transform_ransac(scene.pairs, camera, camera).valid);
}

TEST(RigidRansac, RejectsWrongMatchesUnderNoise) {
  const PinholeCamera camera = test::tum_camera();
  for (const double scale : {1.0, 0.6}) {
    const Sim3 truth = loop_transform(scale);
    const PairScene scene = make_scene(camera, truth, 200, 0.5, 0.4, 43);
    RigidSettings settings;
    settings.estimate_scale = scale != 1.0;
    const RigidResult result = estimate_transform_ransac(scene.pairs, camera, camera, settings);
    ASSERT_TRUE(result.valid) << "scale " << scale;
    int true_inliers = 0;
    int kept = 0;
    for (std::size_t i = 0; i < scene.pairs.size(); ++i) {
      if (scene.is_outlier[i]) {
        EXPECT_FALSE(result.inliers[i]) << "wrong match " << i << " accepted, scale " << scale;
      } else {
        ++true_inliers;
        kept += result.inliers[i] ? 1 : 0;
      }
    }
    // 1 % depth noise moves a reprojection along the ray only; most matches stay in the gate.
    EXPECT_GE(kept, static_cast<int>(0.8 * true_inliers)) << "scale " << scale;
    EXPECT_LT(rotation_error(result.S_a_b, truth), 0.01) << "scale " << scale;
    EXPECT_LT(translation_error(result.S_a_b, truth), 0.05) << "scale " << scale;
    EXPECT_NEAR(result.S_a_b.scale(), scale, 0.02 * scale);
  }
}

TEST(RigidRansac, SameSeedReproducesBitForBit) {
  const PinholeCamera camera = test::tum_camera();
  const PairScene scene = make_scene(camera, loop_transform(1.0), 150, 0.5, 0.5, 44);
  const RigidResult a = estimate_transform_ransac(scene.pairs, camera, camera);
  const RigidResult b = estimate_transform_ransac(scene.pairs, camera, camera);
  ASSERT_TRUE(a.valid);
  EXPECT_TRUE(a.S_a_b.matrix() == b.S_a_b.matrix());
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(RigidRansac, TooFewPairsAreInvalid) {
  const PinholeCamera camera = test::tum_camera();
  const PairScene scene = make_scene(camera, loop_transform(1.0), 19, 0.0, 0.0, 45);
  const RigidResult result = estimate_transform_ransac(scene.pairs, camera, camera);
  EXPECT_FALSE(result.valid);  // min_inliers is 20
  EXPECT_EQ(result.inliers, std::vector<bool>(19, false));
  EXPECT_FALSE(estimate_transform_ransac({}, camera, camera).valid);
}

TEST(RigidRansac, CollinearOrCoincidentPointsAreInvalid) {
  const PinholeCamera camera = test::tum_camera();
  const Sim3 S_b_a = loop_transform(1.0).inverse();
  std::vector<PointPairObservation> collinear;
  std::vector<PointPairObservation> coincident;
  for (int i = 0; i < 40; ++i) {
    PointPairObservation p;
    p.point_a = Eigen::Vector3d(-0.5, -0.2, 3.0) + 0.025 * i * Eigen::Vector3d(1.0, 0.4, 0.5);
    p.point_b = S_b_a * p.point_a;
    p.pixel_a = camera.project(p.point_a);
    p.pixel_b = camera.project(p.point_b);
    collinear.push_back(p);
    p.point_a = Eigen::Vector3d(0.1, 0.2, 3.0);
    p.point_b = S_b_a * p.point_a;
    p.pixel_a = camera.project(p.point_a);
    p.pixel_b = camera.project(p.point_b);
    coincident.push_back(p);
  }
  EXPECT_FALSE(estimate_transform_ransac(collinear, camera, camera).valid);
  RigidSettings sim3;
  sim3.estimate_scale = true;
  EXPECT_FALSE(estimate_transform_ransac(collinear, camera, camera, sim3).valid);
  EXPECT_FALSE(estimate_transform_ransac(coincident, camera, camera, sim3).valid);
}

}  // namespace
}  // namespace stillslam::solve
