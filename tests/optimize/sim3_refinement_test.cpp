#include "stillslam/optimize/sim3_refinement.hpp"

#include <iostream>

#include <gtest/gtest.h>

#include "solve/point_pair_scene.hpp"

namespace stillslam {
namespace {

using solve::test::make_scene;
using solve::test::PairScene;
using solve::test::tum_camera;

Sim3 loop_transform() {
  return Sim3(0.6,
              SE3(so3_exp(Eigen::Vector3d(0.02, 0.15, -0.05)), Eigen::Vector3d(-0.3, 0.05, 0.2)));
}

double rotation_error(const Sim3& a, const Sim3& b) {
  return (a.rigid().inverse() * b.rigid()).rotation_angle();
}

TEST(Sim3Refinement, ExactPixelsBringAPerturbedStartToTheTruth) {
  const PinholeCamera camera = tum_camera();
  const Sim3 truth = loop_transform();
  const PairScene scene = make_scene(camera, truth, 80, 0.0, 0.0, 7);
  // 10 % off in scale, about 1.7 degrees and 5 cm off in the rest.
  const Sim3 start(0.66, SE3(so3_exp(Eigen::Vector3d(0.01, -0.02, 0.02)), Eigen::Vector3d::Zero()) *
                             truth.rigid() *
                             SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.05, 0.0, 0.0)));
  const Sim3RefinementResult result =
      refine_sim3(scene.pairs, std::vector<bool>(scene.pairs.size(), true), camera, camera, start);
  EXPECT_EQ(result.inlier_count, 80);
  EXPECT_NEAR(result.S_a_b.scale(), truth.scale(), 1e-6);
  EXPECT_LT(rotation_error(result.S_a_b, truth), 1e-6);
  EXPECT_LT((result.S_a_b.translation() - truth.translation()).norm(), 1e-6);
}

TEST(Sim3Refinement, DropsWrongMatchesAndImprovesOnTheClosedForm) {
  const PinholeCamera camera = tum_camera();
  const Sim3 truth = loop_transform();
  const PairScene scene = make_scene(camera, truth, 200, 1.0, 0.2, 8);
  solve::RigidSettings sim3;
  sim3.estimate_scale = true;
  const solve::RigidResult ransac =
      solve::estimate_transform_ransac(scene.pairs, camera, camera, sim3);
  ASSERT_TRUE(ransac.valid);
  // Every pair is handed in, wrong matches included: the refinement must drop them itself.
  const Sim3RefinementResult result = refine_sim3(
      scene.pairs, std::vector<bool>(scene.pairs.size(), true), camera, camera, ransac.S_a_b);
  int wrong_kept = 0;
  int right_kept = 0;
  int right = 0;
  for (std::size_t i = 0; i < scene.pairs.size(); ++i) {
    wrong_kept += scene.is_outlier[i] && result.inliers[i] ? 1 : 0;
    right += scene.is_outlier[i] ? 0 : 1;
    right_kept += !scene.is_outlier[i] && result.inliers[i] ? 1 : 0;
  }
  const double scale_error_ransac = std::abs(ransac.S_a_b.scale() - truth.scale());
  const double scale_error_refined = std::abs(result.S_a_b.scale() - truth.scale());
  std::cout << "[ sim3 refinement ] scale error " << scale_error_ransac << " -> "
            << scale_error_refined << ", rotation error " << rotation_error(ransac.S_a_b, truth)
            << " -> " << rotation_error(result.S_a_b, truth) << " rad, kept " << right_kept << "/"
            << right << " right and " << wrong_kept << " wrong matches\n";
  EXPECT_EQ(wrong_kept, 0);
  EXPECT_GE(right_kept, static_cast<int>(0.9 * right));
  // Pixels carry the information at 1 px noise; the closed form fits the noisier 3D points (1 %
  // of their depth), whose error shows most in the rotation (measured: 4x lower after).
  EXPECT_LT(rotation_error(result.S_a_b, truth), rotation_error(ransac.S_a_b, truth));
  EXPECT_LT(rotation_error(result.S_a_b, truth), 0.005);
  EXPECT_LT(scale_error_refined, 0.01 * truth.scale());
}

}  // namespace
}  // namespace stillslam
