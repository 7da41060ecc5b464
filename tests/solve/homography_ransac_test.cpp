#include "stillslam/solve/homography_ransac.hpp"

#include <gtest/gtest.h>

#include "synthetic_scene.hpp"

namespace stillslam::solve {
namespace {

using test::SceneRandom;

// The homography a plane n^T X = d (camera 1's frame) induces between the views:
// H = K (R + t n^T / d) K^-1 (Hartley & Zisserman eq. 13.2), unit Frobenius norm.
Eigen::Matrix3d plane_homography(const PinholeCamera& camera, const SE3& T_c2_c1,
                                 const Eigen::Vector3d& normal, double distance) {
  const Eigen::Matrix3d K = camera.intrinsic_matrix_eigen();
  const Eigen::Matrix3d H =
      K * (T_c2_c1.rotation_matrix() + T_c2_c1.translation() * normal.transpose() / distance) *
      K.inverse();
  return H / H.norm();
}

double homography_difference(const Eigen::Matrix3d& estimate, const Eigen::Matrix3d& truth) {
  return std::min((estimate - truth).norm(), (estimate + truth).norm());
}

struct PlaneMatches {
  std::vector<Eigen::Vector2d> first;
  std::vector<Eigen::Vector2d> second;
};

// Pixels of points on the plane z = 4 m of camera 1 (tilted about x), seen in both views.
PlaneMatches plane_matches(const PinholeCamera& camera, const SE3& T_c2_c1, int count,
                           double noise_px, unsigned seed, Eigen::Vector3d* normal,
                           double* distance) {
  SceneRandom random(seed);
  *normal = Eigen::Vector3d(0.0, -0.3, 1.0).normalized();
  *distance = 4.0;
  PlaneMatches matches;
  while (static_cast<int>(matches.first.size()) < count) {
    const Eigen::Vector2d pixel = random.image_pixel(camera);
    const Eigen::Vector3d ray = camera.unproject(pixel, 1.0);
    const Eigen::Vector3d point = ray * (*distance / normal->dot(ray));
    const Eigen::Vector3d in_second = T_c2_c1 * point;
    const Eigen::Vector2d seen = camera.project(in_second);
    if (in_second.z() <= 0.0 || !camera.is_inside(seen)) {
      continue;
    }
    matches.first.push_back(pixel + random.pixel_noise(noise_px));
    matches.second.push_back(seen + random.pixel_noise(noise_px));
  }
  return matches;
}

TEST(HomographyDlt, RecoversThePlaneHomographyFromExactMatches) {
  const PinholeCamera camera = test::tum_camera();
  Eigen::Vector3d normal;
  double distance = 0.0;
  const PlaneMatches matches =
      plane_matches(camera, test::generic_motion(), 8, 0.0, 1, &normal, &distance);
  const auto H = homography_dlt(matches.first, matches.second);
  ASSERT_TRUE(H.has_value());
  EXPECT_LT(
      homography_difference(*H, plane_homography(camera, test::generic_motion(), normal, distance)),
      1e-9);
}

TEST(HomographyDlt, RejectsTooFewPairsAndCollinearSamples) {
  const std::vector<Eigen::Vector2d> three{{0, 0}, {10, 0}, {0, 10}};
  EXPECT_FALSE(homography_dlt(three, three).has_value());
  // Four points on one line leave the homography undetermined off that line.
  const std::vector<Eigen::Vector2d> line{{0, 0}, {10, 10}, {20, 20}, {35, 35}};
  const std::vector<Eigen::Vector2d> moved{{5, 1}, {15, 11}, {25, 21}, {40, 36}};
  EXPECT_FALSE(homography_dlt(line, moved).has_value());
}

TEST(ScoreHomography, GatesEachPairInBothImagesAndScoresTheTruncatedChiSquare) {
  const PinholeCamera camera = test::tum_camera();
  Eigen::Vector3d normal;
  double distance = 0.0;
  PlaneMatches matches =
      plane_matches(camera, test::generic_motion(), 50, 0.0, 2, &normal, &distance);
  const Eigen::Matrix3d H = plane_homography(camera, test::generic_motion(), normal, distance);
  matches.second[7] += Eigen::Vector2d(10.0, 0.0);  // chi2 = 100 in the second image
  std::vector<bool> inliers(matches.first.size(), false);
  const HomographyScore score = score_homography(H, matches.first, matches.second, {}, &inliers);
  EXPECT_EQ(score.inlier_count, 49);
  EXPECT_FALSE(inliers[7]);
  EXPECT_TRUE(inliers[6]);
  // 49 exact pairs score 5.991 in each image; the outlier scores in neither.
  EXPECT_NEAR(score.value, 49 * 2 * 5.991, 1e-6);
}

}  // namespace
}  // namespace stillslam::solve
