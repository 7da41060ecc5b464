#include "stillslam/solve/pnp_ransac.hpp"

#include <gtest/gtest.h>

#include "synthetic_scene.hpp"

namespace stillslam::solve {
namespace {

using test::SceneRandom;

SE3 true_pose() {
  return SE3(so3_exp(Eigen::Vector3d(0.3, -0.6, 0.2)), Eigen::Vector3d(0.4, -1.2, 2.5));
}

struct PnpScene {
  std::vector<PnpCorrespondence> correspondences;
  std::vector<bool> is_outlier;
};

// Points seen by `T_camera_world`; octaves 0-7 with noise scaled by each octave's sigma.
PnpScene make_scene(const PinholeCamera& camera, const SE3& T_camera_world, int count,
                    double noise_per_sigma, double outlier_fraction, unsigned seed) {
  SceneRandom random(seed);
  PnpScene scene;
  for (int i = 0; i < count; ++i) {
    PnpCorrespondence c;
    c.point_world = random.visible_point(camera, T_camera_world);
    c.sigma2 = test::octave_sigma2(random.integer(0, 7));
    c.pixel = camera.project(T_camera_world * c.point_world);
    bool outlier = random.uniform(0.0, 1.0) < outlier_fraction;
    if (outlier) {
      const Eigen::Vector2d moved = random.image_pixel(camera);
      // Only a pixel far outside the gate is a real outlier.
      outlier = (moved - c.pixel).squaredNorm() > 4.0 * 5.991 * c.sigma2;
      c.pixel = moved;
    } else if (noise_per_sigma > 0.0) {
      c.pixel += random.pixel_noise(noise_per_sigma * std::sqrt(c.sigma2));
    }
    scene.correspondences.push_back(c);
    scene.is_outlier.push_back(outlier);
  }
  return scene;
}

TEST(PnpRansac, RecoversTheExactPoseWithoutNoise) {
  const PinholeCamera camera = test::tum_camera();
  const PnpScene scene = make_scene(camera, true_pose(), 60, 0.0, 0.0, 31);
  const PnpResult result = estimate_pose_pnp_ransac(scene.correspondences, camera);
  ASSERT_TRUE(result.valid);
  EXPECT_EQ(result.inlier_count, 60);
  EXPECT_LT(test::rotation_error_rad(result.T_camera_world, true_pose()), 1e-9);
  EXPECT_LT((result.T_camera_world.translation() - true_pose().translation()).norm(), 1e-9);
  EXPECT_LT(result.rms_reprojection_px, 1e-6);
}

TEST(PnpRansac, RejectsOutliersAndRefinesUnderNoise) {
  const PinholeCamera camera = test::tum_camera();
  const PnpScene scene = make_scene(camera, true_pose(), 300, 0.5, 0.35, 32);
  const PnpResult result = estimate_pose_pnp_ransac(scene.correspondences, camera);
  ASSERT_TRUE(result.valid);
  int true_inliers = 0;
  int kept = 0;
  for (std::size_t i = 0; i < scene.is_outlier.size(); ++i) {
    if (scene.is_outlier[i]) {
      EXPECT_FALSE(result.inliers[i]) << "outlier " << i << " accepted";
    } else {
      ++true_inliers;
      kept += result.inliers[i] ? 1 : 0;
    }
  }
  // Noise of 0.5 sigma per axis: |e|^2 / sigma^2 ~ 0.25 chi2(2), inside 5.991 with p ~ 1 - 6e-6.
  EXPECT_GE(kept, true_inliers - 2);
  // ~200 points, 0.5 sigma noise, 2-6 m depth: the pose is good to a few mm and mrad.
  EXPECT_LT(test::rotation_error_rad(result.T_camera_world, true_pose()), 2e-3);
  const Eigen::Vector3d centre_error =
      result.T_camera_world.inverse().translation() - true_pose().inverse().translation();
  EXPECT_LT(centre_error.norm(), 0.01);
}

TEST(PnpRansac, GateScalesWithTheOctaveSigma) {
  const PinholeCamera camera = test::tum_camera();
  PnpScene scene = make_scene(camera, true_pose(), 40, 0.0, 0.0, 33);
  for (auto& c : scene.correspondences) {
    c.sigma2 = 1.0;
  }
  // 4 px off: 16 > 5.991 at octave 0, but 16 < 5.991 * 1.2^8 = 25.8 at octave 4.
  scene.correspondences[0].pixel.x() += 4.0;
  scene.correspondences[1].pixel.x() += 4.0;
  scene.correspondences[1].sigma2 = test::octave_sigma2(4);
  const PnpResult result = estimate_pose_pnp_ransac(scene.correspondences, camera);
  ASSERT_TRUE(result.valid);
  EXPECT_FALSE(result.inliers[0]);
  EXPECT_TRUE(result.inliers[1]);
  EXPECT_EQ(result.inlier_count, 39);
}

TEST(PnpRansac, SameSeedReproducesBitForBit) {
  const PinholeCamera camera = test::tum_camera();
  const PnpScene scene = make_scene(camera, true_pose(), 200, 1.0, 0.5, 34);
  const PnpResult a = estimate_pose_pnp_ransac(scene.correspondences, camera);
  const PnpResult b = estimate_pose_pnp_ransac(scene.correspondences, camera);
  ASSERT_TRUE(a.valid);
  EXPECT_TRUE(a.T_camera_world.matrix() == b.T_camera_world.matrix());
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(PnpRansac, TooFewCorrespondencesAreInvalid) {
  const PinholeCamera camera = test::tum_camera();
  const PnpScene scene = make_scene(camera, true_pose(), 9, 0.0, 0.0, 35);  // min_inliers is 10
  const PnpResult result = estimate_pose_pnp_ransac(scene.correspondences, camera);
  EXPECT_FALSE(result.valid);
  EXPECT_EQ(result.inliers, std::vector<bool>(9, false));
  EXPECT_FALSE(estimate_pose_pnp_ransac({}, camera).valid);

  PnpSettings four;
  four.ransac.min_inliers = 3;  // still at least the 4-point minimal sample
  const std::span<const PnpCorrespondence> three(scene.correspondences.data(), 3);
  EXPECT_FALSE(estimate_pose_pnp_ransac(three, camera, four).valid);
}

TEST(PnpRansac, CollinearPointsAreInvalid) {
  const PinholeCamera camera = test::tum_camera();
  std::vector<PnpCorrespondence> correspondences;
  const SE3 pose = true_pose();
  const Eigen::Vector3d centre = pose.inverse() * Eigen::Vector3d(0.0, 0.0, 4.0);
  const Eigen::Vector3d direction = pose.inverse().rotation() * Eigen::Vector3d(1.0, 0.3, 0.2);
  for (int i = 0; i < 30; ++i) {
    PnpCorrespondence c;
    c.point_world = centre + (0.05 * i - 0.75) * direction;
    c.pixel = camera.project(pose * c.point_world);
    correspondences.push_back(c);
  }
  EXPECT_FALSE(estimate_pose_pnp_ransac(correspondences, camera).valid);
}

TEST(PnpRansac, PureOutliersAreInvalid) {
  const PinholeCamera camera = test::tum_camera();
  SceneRandom random(36);
  std::vector<PnpCorrespondence> correspondences;
  for (int i = 0; i < 100; ++i) {
    correspondences.push_back(
        {random.visible_point(camera, true_pose()), random.image_pixel(camera), 1.0});
  }
  const PnpResult result = estimate_pose_pnp_ransac(correspondences, camera);
  EXPECT_FALSE(result.valid);
  EXPECT_EQ(result.iterations, 300);
}

}  // namespace
}  // namespace stillslam::solve
