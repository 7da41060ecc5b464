#pragma once
// Matched 3D points seen by two cameras, for the loop-transform tests (solve/rigid_ransac and
// optimize/sim3_refinement).
#include <cmath>
#include <vector>

#include "solve/synthetic_scene.hpp"
#include "stillslam/solve/rigid_ransac.hpp"

namespace stillslam::solve::test {

struct PairScene {
  std::vector<PointPairObservation> pairs;
  std::vector<bool> is_outlier;
};

// Points seen by camera a (2-6 m), mapped into camera b by S_b_a; pixels projected in each with
// octave-scaled noise. Outliers get a point in b unrelated to the one in a (a wrong match).
inline PairScene make_scene(const PinholeCamera& camera, const Sim3& S_a_b, int count,
                            double noise_px, double outlier_fraction, unsigned seed) {
  SceneRandom random(seed);
  const Sim3 S_b_a = S_a_b.inverse();
  PairScene scene;
  while (static_cast<int>(scene.pairs.size()) < count) {
    PointPairObservation p;
    p.point_a = random.visible_point(camera, SE3());
    p.point_b = S_b_a * p.point_a;
    if (p.point_b.z() <= 0.0 || !camera.is_inside(camera.project(p.point_b))) {
      continue;
    }
    p.sigma2_a = octave_sigma2(random.integer(0, 7));
    p.sigma2_b = octave_sigma2(random.integer(0, 7));
    bool outlier = random.uniform(0.0, 1.0) < outlier_fraction;
    if (outlier) {
      p.point_b = S_b_a * random.visible_point(camera, SE3());
      outlier = (p.point_b - S_b_a * p.point_a).norm() > 0.3;
    }
    p.pixel_a = camera.project(p.point_a);
    p.pixel_b = camera.project(p.point_b);
    if (noise_px > 0.0) {
      p.pixel_a += random.pixel_noise(noise_px * std::sqrt(p.sigma2_a));
      p.pixel_b += random.pixel_noise(noise_px * std::sqrt(p.sigma2_b));
      // The 3D points come from noisy depth (RGB-D) or triangulation: 1 % of their distance.
      p.point_a += random.normal(0.01) * p.point_a;
      p.point_b += random.normal(0.01) * p.point_b;
    }
    scene.pairs.push_back(p);
    scene.is_outlier.push_back(outlier);
  }
  return scene;
}

}  // namespace stillslam::solve::test
