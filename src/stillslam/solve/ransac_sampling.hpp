#pragma once
// Deterministic RANSAC plumbing shared by the solvers: drawing minimal samples from a seeded
// std::mt19937 and the adaptive iteration count. std::uniform_int_distribution is avoided on
// purpose: its algorithm is implementation-defined, so the same seed could draw different
// samples with another standard library; the bounded draw below is specified here.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace stillslam::solve {

// The seed every solver uses unless told otherwise, so two runs reproduce bit for bit.
inline constexpr std::uint32_t kDefaultRansacSeed = 5489U;  // std::mt19937's own default

// Settings common to every RANSAC loop here (ORB-SLAM's SetRansacParameters).
struct RansacSettings {
  double probability = 0.99;  // wanted chance that one sample is all inliers
  int min_inliers = 10;       // a model with fewer inliers is no result
  int max_iterations = 300;
  std::uint32_t seed = kDefaultRansacSeed;
};

// Uniform integer in [0, bound) by rejection (no modulo bias); bound must be > 0.
inline std::size_t uniform_index(std::mt19937& rng, std::size_t bound) {
  const std::uint64_t range = std::uint64_t{std::mt19937::max()} + 1U;  // 2^32 outputs
  const std::uint64_t limit = range - range % bound;
  std::uint64_t draw = rng();
  while (draw >= limit) {
    draw = rng();
  }
  return static_cast<std::size_t>(draw % bound);
}

// `count` distinct indices in [0, population), in draw order; population must be >= count.
// Rejection of repeats is cheap because minimal samples are tiny (3 to 8) next to population.
inline void draw_distinct_indices(std::mt19937& rng, std::size_t population, std::size_t count,
                                  std::vector<std::size_t>& sample) {
  sample.clear();
  while (sample.size() < count) {
    const std::size_t index = uniform_index(rng, population);
    bool repeated = false;
    for (const std::size_t taken : sample) {
      repeated = repeated || taken == index;
    }
    if (!repeated) {
      sample.push_back(index);
    }
  }
}

// Iterations after which a sample of `sample_size` all-inlier points has been drawn with
// `probability`, for the inlier ratio seen so far: log(1 - p) / log(1 - w^s)
// (Fischler & Bolles 1981; Hartley & Zisserman, eq. 4.18). Capped at max_iterations.
inline int required_ransac_iterations(double inlier_ratio, int sample_size, double probability,
                                      int max_iterations) {
  const double all_inlier_chance = std::pow(inlier_ratio, sample_size);
  if (all_inlier_chance >= 1.0) {
    return 1;
  }
  if (all_inlier_chance <= 0.0 || probability <= 0.0) {
    return max_iterations;
  }
  const double needed = std::ceil(std::log(1.0 - probability) / std::log1p(-all_inlier_chance));
  if (!(needed < static_cast<double>(max_iterations))) {
    return max_iterations;
  }
  return needed < 1.0 ? 1 : static_cast<int>(needed);
}

}  // namespace stillslam::solve
