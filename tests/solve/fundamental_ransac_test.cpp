#include "stillslam/solve/fundamental_ransac.hpp"

#include <gtest/gtest.h>

#include <iostream>

#include "synthetic_scene.hpp"

namespace stillslam::solve {
namespace {

using test::SceneRandom;

// F = K^-T [t]x R K^-1 for T_c2_c1 = (R, t) (Hartley & Zisserman eq. 9.12), unit Frobenius norm.
Eigen::Matrix3d true_fundamental(const PinholeCamera& camera, const SE3& T_c2_c1) {
  const Eigen::Matrix3d K_inverse = camera.intrinsic_matrix_eigen().inverse();
  const Eigen::Matrix3d E = hat(T_c2_c1.translation()) * T_c2_c1.rotation_matrix();
  const Eigen::Matrix3d F = K_inverse.transpose() * E * K_inverse;
  return F / F.norm();
}

// F is defined up to sign: the closer of +-estimate.
double fundamental_difference(const Eigen::Matrix3d& estimate, const Eigen::Matrix3d& truth) {
  return std::min((estimate - truth).norm(), (estimate + truth).norm());
}

struct MatchedPixels {
  std::vector<Eigen::Vector2d> first;
  std::vector<Eigen::Vector2d> second;
  std::vector<bool> is_outlier;
  std::vector<Eigen::Vector2d> clean_first;  // noise-free projections of the inliers' points
  std::vector<Eigen::Vector2d> clean_second;
};

MatchedPixels two_view_matches(const PinholeCamera& camera, const SE3& T_c2_c1, int count,
                               double noise_px, double outlier_fraction, unsigned seed) {
  SceneRandom random(seed);
  MatchedPixels matches;
  while (static_cast<int>(matches.first.size()) < count) {
    const Eigen::Vector3d point = random.visible_point(camera, SE3());
    const Eigen::Vector3d in_second = T_c2_c1 * point;
    if (in_second.z() <= 0.0 || !camera.is_inside(camera.project(in_second))) {
      continue;
    }
    Eigen::Vector2d p1 = camera.project(point);
    Eigen::Vector2d p2 = camera.project(in_second);
    matches.clean_first.push_back(p1);
    matches.clean_second.push_back(p2);
    bool outlier = random.uniform(0.0, 1.0) < outlier_fraction;
    if (outlier) {
      p2 = random.image_pixel(camera);
      // A random pixel can land on the epipolar line by chance; only far ones count as outliers.
      outlier = epipolar_distance(true_fundamental(camera, T_c2_c1), p1, p2) > 5.0;
    } else if (noise_px > 0.0) {
      p1 += random.pixel_noise(noise_px);
      p2 += random.pixel_noise(noise_px);
    }
    matches.first.push_back(p1);
    matches.second.push_back(p2);
    matches.is_outlier.push_back(outlier);
  }
  return matches;
}

TEST(EpipolarDistance, IsThePointToLineDistanceOfEq11) {
  // Sideways translation with identity intrinsics: F = [t]x with t = (1, 0, 0), and l2 = F p1 is
  // the row y = y1, so the distance is |y2 - y1|.
  const Eigen::Matrix3d F = hat(Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_NEAR(epipolar_distance(F, {3.0, 2.0}, {10.0, 2.0}), 0.0, 1e-15);
  EXPECT_NEAR(epipolar_distance(F, {3.0, 2.0}, {-4.0, 5.5}), 3.5, 1e-15);
  // Scaling F does not change the distance.
  EXPECT_NEAR(epipolar_distance(7.0 * F, {3.0, 2.0}, {-4.0, 5.5}), 3.5, 1e-14);
  // A general line: l = (X, Y, Z); distance of p2 = |X x + Y y + Z| / sqrt(X^2 + Y^2).
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  G(0, 2) = 3.0;   // X = 3
  G(1, 2) = 4.0;   // Y = 4
  G(2, 2) = -5.0;  // Z = -5 for p1 = any (Fp1 only reads the homogeneous 1)
  EXPECT_NEAR(epipolar_distance(G, {0.0, 0.0}, {2.0, 1.0}), std::abs(6.0 + 4.0 - 5.0) / 5.0, 1e-15);
}

TEST(EpipolarDistance, IsInfiniteWhenThereIsNoLine) {
  EXPECT_TRUE(std::isinf(epipolar_distance(Eigen::Matrix3d::Zero(), {1.0, 2.0}, {3.0, 4.0})));
}

TEST(FundamentalEightPoint, RecoversTheTrueMatrixWithoutNoise) {
  const PinholeCamera camera = test::tum_camera();
  const SE3 motion = test::generic_motion();
  const MatchedPixels matches = two_view_matches(camera, motion, 8, 0.0, 0.0, 21);
  const auto F = fundamental_eight_point(matches.first, matches.second);
  ASSERT_TRUE(F.has_value());
  EXPECT_LT(fundamental_difference(*F, true_fundamental(camera, motion)), 1e-9);
  EXPECT_NEAR(F->norm(), 1.0, 1e-12);
  EXPECT_NEAR(F->determinant(), 0.0, 1e-12);
}

TEST(FundamentalRansac, RecoversTheTrueMatrixWithoutNoise) {
  const PinholeCamera camera = test::tum_camera();
  const SE3 motion = test::generic_motion();
  const MatchedPixels matches = two_view_matches(camera, motion, 150, 0.0, 0.0, 22);
  const FundamentalResult result = estimate_fundamental_ransac(matches.first, matches.second);
  ASSERT_TRUE(result.valid);
  EXPECT_LT(fundamental_difference(result.F, true_fundamental(camera, motion)), 1e-9);
  EXPECT_EQ(result.inlier_count, 150);
  EXPECT_EQ(result.iterations, 1);  // all inliers: one sample suffices with p = 0.99
  for (std::size_t i = 0; i < matches.first.size(); ++i) {
    EXPECT_LT(epipolar_distance(result.F, matches.first[i], matches.second[i]), 1e-9);
  }
}

TEST(FundamentalRansac, SeparatesOutliersUnderNoise) {
  const PinholeCamera camera = test::tum_camera();
  const SE3 motion = test::generic_motion();
  const MatchedPixels matches = two_view_matches(camera, motion, 400, 0.5, 0.3, 23);
  const FundamentalResult result = estimate_fundamental_ransac(matches.first, matches.second);
  ASSERT_TRUE(result.valid);
  ASSERT_EQ(result.inliers.size(), matches.first.size());

  const Eigen::Matrix3d truth = true_fundamental(camera, motion);
  int true_inliers = 0;
  int kept_true_inliers = 0;
  double true_inlier_distance_sum = 0.0;
  for (std::size_t i = 0; i < matches.first.size(); ++i) {
    if (matches.is_outlier[i]) {
      EXPECT_FALSE(result.inliers[i]) << "outlier " << i << " accepted";
      continue;
    }
    // Skip random pixels that happened to land within 5 px of their true epipolar line.
    if (epipolar_distance(truth, matches.first[i], matches.second[i]) > 3.0) {
      continue;
    }
    ++true_inliers;
    kept_true_inliers += result.inliers[i] ? 1 : 0;
    true_inlier_distance_sum += epipolar_distance(result.F, matches.first[i], matches.second[i]);
  }
  // Noise of 0.5 px per axis in both images: the distance of a true match to its line is about
  // N(0, 0.5 sqrt(2)) and the 1.96 sigma (sigma = 1 px) gate keeps ~99.4 % of them.
  EXPECT_GE(kept_true_inliers, static_cast<int>(0.97 * true_inliers));
  EXPECT_LT(true_inlier_distance_sum / true_inliers, 1.0);
  // Exact matches lie close to the estimate's lines everywhere in the image. Fitting ~270 matches
  // with 0.5 px noise leaves a line error of about 0.5 sqrt(7 / 270) = 0.08 px on average.
  double clean_distance_sum = 0.0;
  double clean_distance_max = 0.0;
  for (std::size_t i = 0; i < matches.clean_first.size(); ++i) {
    const double d = epipolar_distance(result.F, matches.clean_first[i], matches.clean_second[i]);
    clean_distance_sum += d;
    clean_distance_max = std::max(clean_distance_max, d);
  }
  std::cout << "[ epipolar ] exact matches under the estimated F: mean "
            << clean_distance_sum / static_cast<double>(matches.clean_first.size()) << " px, max "
            << clean_distance_max << " px\n";
  EXPECT_LT(clean_distance_sum / static_cast<double>(matches.clean_first.size()), 0.25);
  EXPECT_LT(clean_distance_max, 1.0);
}

TEST(FundamentalRansac, SameSeedReproducesBitForBit) {
  const PinholeCamera camera = test::tum_camera();
  const MatchedPixels matches = two_view_matches(camera, test::generic_motion(), 300, 0.5, 0.3, 24);
  const FundamentalResult a = estimate_fundamental_ransac(matches.first, matches.second);
  const FundamentalResult b = estimate_fundamental_ransac(matches.first, matches.second);
  ASSERT_TRUE(a.valid);
  EXPECT_TRUE(a.F == b.F);  // exact equality, not approximate
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.iterations, b.iterations);

  FundamentalSettings other_seed;
  other_seed.ransac.seed = 12345;
  const FundamentalResult c =
      estimate_fundamental_ransac(matches.first, matches.second, other_seed);
  // Another seed draws other samples: still a model, not necessarily the same consensus (with
  // 8-point samples and ORB-SLAM's 200-iteration cap, a few seeds in a hundred settle on a worse
  // one).
  EXPECT_TRUE(c.valid);
}

TEST(FundamentalRansac, TooFewOrMismatchedPairsAreInvalid) {
  const PinholeCamera camera = test::tum_camera();
  const MatchedPixels matches = two_view_matches(camera, test::generic_motion(), 7, 0.0, 0.0, 25);
  const FundamentalResult seven = estimate_fundamental_ransac(matches.first, matches.second);
  EXPECT_FALSE(seven.valid);
  EXPECT_EQ(seven.inliers, std::vector<bool>(7, false));
  EXPECT_FALSE(fundamental_eight_point(matches.first, matches.second).has_value());

  const std::vector<Eigen::Vector2d> fewer(matches.first.begin(), matches.first.end() - 1);
  EXPECT_FALSE(estimate_fundamental_ransac(fewer, matches.second).valid);
  EXPECT_FALSE(estimate_fundamental_ransac({}, {}).valid);
}

TEST(FundamentalRansac, CollinearPointsAreDegenerate) {
  const PinholeCamera camera = test::tum_camera();
  const SE3 motion = test::generic_motion();
  std::vector<Eigen::Vector2d> first;
  std::vector<Eigen::Vector2d> second;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d point =
        Eigen::Vector3d(-1.0, -0.5, 3.0) + 0.04 * i * Eigen::Vector3d(1.0, 0.5, 0.6);
    first.push_back(camera.project(point));
    second.push_back(camera.project(motion * point));
  }
  EXPECT_FALSE(fundamental_eight_point(first, second).has_value());
  const FundamentalResult result = estimate_fundamental_ransac(first, second);
  EXPECT_FALSE(result.valid);
  EXPECT_EQ(result.inlier_count, 0);
  EXPECT_TRUE(result.F.isZero());
}

TEST(FundamentalRansac, CoincidentCamerasAreDegenerate) {
  // A pure rotation maps pixels by a homography: F = [e]x H for every e, so no F is determined.
  const PinholeCamera camera = test::tum_camera();
  const SE3 rotation_only(so3_exp(Eigen::Vector3d(0.02, 0.1, -0.03)), Eigen::Vector3d::Zero());
  const MatchedPixels matches = two_view_matches(camera, rotation_only, 100, 0.0, 0.0, 26);
  EXPECT_FALSE(fundamental_eight_point(matches.first, matches.second).has_value());
  EXPECT_FALSE(estimate_fundamental_ransac(matches.first, matches.second).valid);
}

}  // namespace
}  // namespace stillslam::solve
