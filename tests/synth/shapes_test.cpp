#include "stillslam/synth/shapes.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "stillslam/synth/random.hpp"

namespace stillslam::synth {
namespace {

TEST(BoxShape, HitFromOutsideLiesOnTheSurfaceWithTheEnteringFace) {
  const BoxShape box({0.5, 0.3, 0.2});
  const LocalRay ray{{2.0, 0.1, 0.05}, {-1.0, 0.0, 0.0}};
  FaceHit hit;
  ASSERT_TRUE(box.intersect_from_outside(ray, 100.0, hit));
  EXPECT_NEAR(hit.t, 1.5, 1e-12);
  EXPECT_EQ(hit.face, 1);  // +x face
  const Eigen::Vector3d point = ray.origin + hit.t * ray.direction;
  EXPECT_NEAR(box.signed_distance(point), 0.0, 1e-12);
  const SurfacePoint surface = box.surface_at(hit.face, point, false);
  EXPECT_TRUE(surface.normal.isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(surface.uv.x(), 0.1 + 0.3, 1e-12);  // y + half y
  EXPECT_NEAR(surface.uv.y(), 0.05 + 0.2, 1e-12);
}

TEST(BoxShape, MissesAndRespectsTheNearestHitSoFar) {
  const BoxShape box({0.5, 0.5, 0.5});
  FaceHit hit;
  EXPECT_FALSE(box.intersect_from_outside({{2.0, 2.0, 0.0}, {-1.0, 0.0, 0.0}}, 100.0, hit));
  EXPECT_FALSE(box.intersect_from_outside({{2.0, 0.0, 0.0}, {1.0, 0.0, 0.0}}, 100.0, hit));
  EXPECT_FALSE(box.intersect_from_outside({{2.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}}, 1.0, hit));
  // From inside, an outside test finds nothing (the camera is never in a box).
  EXPECT_FALSE(box.intersect_from_outside({{0.0, 0.0, 0.0}, {1.0, 0.2, 0.0}}, 100.0, hit));
}

TEST(BoxShape, InsideHitsAreOnTheWallsForRandomRays) {
  const BoxShape room({2.0, 2.5, 1.3});
  RandomStream random(7);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d origin(random.uniform(-1.9, 1.9), random.uniform(-2.4, 2.4),
                                 random.uniform(-1.2, 1.2));
    const Eigen::Vector3d direction(random.normal(), random.normal(), random.normal());
    FaceHit hit;
    ASSERT_TRUE(room.intersect_from_inside({origin, direction}, hit));
    const Eigen::Vector3d point = origin + hit.t * direction;
    EXPECT_NEAR(room.signed_distance(point), 0.0, 1e-9);
    const SurfacePoint surface = room.surface_at(hit.face, point, true);
    EXPECT_LT(surface.normal.dot(direction), 0.0) << "the inside normal faces the viewer";
  }
}

TEST(CylinderShape, HitsSideAndCapsOnTheSurface) {
  const CylinderShape cylinder(0.2, 1.7);
  FaceHit hit;
  const LocalRay side_ray{{1.0, 0.0, 1.0}, {-1.0, 0.0, 0.0}};
  ASSERT_TRUE(cylinder.intersect_from_outside(side_ray, 100.0, hit));
  EXPECT_EQ(hit.face, 0);
  EXPECT_NEAR(hit.t, 0.8, 1e-12);
  const LocalRay top_ray{{0.05, 0.0, 3.0}, {0.0, 0.0, -1.0}};
  ASSERT_TRUE(cylinder.intersect_from_outside(top_ray, 100.0, hit));
  EXPECT_EQ(hit.face, 1);
  EXPECT_NEAR(hit.t, 1.3, 1e-12);
  EXPECT_FALSE(cylinder.intersect_from_outside({{1.0, 0.0, 2.0}, {-1.0, 0.0, 0.0}}, 100.0, hit));

  RandomStream random(11);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d origin(random.uniform(-2, 2), random.uniform(-2, 2),
                                 random.uniform(-1, 3));
    if (cylinder.signed_distance(origin) <= 0.0) {
      continue;
    }
    // A point inside the cylinder: every ray from outside towards it must hit.
    const double angle = random.uniform(0.0, 6.28);
    const double radius = 0.19 * std::sqrt(random.uniform());
    const Eigen::Vector3d target(radius * std::cos(angle), radius * std::sin(angle),
                                 random.uniform(0.01, 1.69));
    ASSERT_TRUE(cylinder.intersect_from_outside({origin, target - origin}, 100.0, hit));
    {
      ++hits;
      const Eigen::Vector3d point = origin + hit.t * (target - origin);
      EXPECT_NEAR(cylinder.signed_distance(point), 0.0, 1e-9);
      EXPECT_LE(hit.t, 1.0 + 1e-12) << "the hit is no farther than a point inside";
    }
  }
  EXPECT_GT(hits, 1000);
}

}  // namespace
}  // namespace stillslam::synth
