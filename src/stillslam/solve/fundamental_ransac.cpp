#include "stillslam/solve/fundamental_ransac.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "stillslam/solve/fundamental_score.hpp"
#include "stillslam/solve/linear_two_view.hpp"

namespace stillslam::solve {
namespace {

constexpr std::size_t kEightPointSample = 8;
constexpr int kFundamentalRefitRounds = 3;

// Local optimisation (Chum, Matas, Kittler 2003, LO-RANSAC): refit the least-squares F on the
// model's inliers and re-gate, a few rounds. The least-squares F averages the inliers' noise where
// a minimal sample fits eight noisy points exactly, so it usually gathers more inliers. The
// truncated score can still prefer the minimal sample (it rewards a few points fitted very
// closely), so a refit is kept whenever it loses no inliers.
void locally_optimise(Eigen::Matrix3d& F, FundamentalScore& score,
                      std::span<const Eigen::Vector2d> pixels1,
                      std::span<const Eigen::Vector2d> pixels2,
                      const FundamentalSettings& settings) {
  std::vector<bool> inliers(pixels1.size(), false);
  std::vector<Eigen::Vector2d> inlier1;
  std::vector<Eigen::Vector2d> inlier2;
  for (int round = 0; round < kFundamentalRefitRounds; ++round) {
    score_fundamental(F, pixels1, pixels2, settings, &inliers);
    inlier1.clear();
    inlier2.clear();
    for (std::size_t i = 0; i < pixels1.size(); ++i) {
      if (inliers[i]) {
        inlier1.push_back(pixels1[i]);
        inlier2.push_back(pixels2[i]);
      }
    }
    const auto refined = fundamental_eight_point(inlier1, inlier2, settings.degeneracy_ratio);
    if (!refined) {
      return;
    }
    const FundamentalScore refined_score =
        score_fundamental(*refined, pixels1, pixels2, settings, nullptr);
    if (refined_score.inlier_count < score.inlier_count) {
      return;
    }
    F = *refined;
    score = refined_score;
  }
}

}  // namespace

// ORB-SLAM's CheckFundamental: chi-square of each transfer direction, truncated at the gate.
FundamentalScore score_fundamental(const Eigen::Matrix3d& F,
                                   std::span<const Eigen::Vector2d> pixels1,
                                   std::span<const Eigen::Vector2d> pixels2,
                                   const FundamentalSettings& settings,
                                   std::vector<bool>* inliers) {
  const double inverse_sigma2 = 1.0 / (settings.sigma_px * settings.sigma_px);
  FundamentalScore score;
  for (std::size_t i = 0; i < pixels1.size(); ++i) {
    bool inlier = true;
    const double chi2_in_second =
        std::pow(epipolar_distance(F, pixels1[i], pixels2[i]), 2) * inverse_sigma2;
    if (chi2_in_second > settings.inlier_chi2) {
      inlier = false;
    } else {
      score.value += settings.score_chi2 - chi2_in_second;
    }
    const double chi2_in_first =
        std::pow(epipolar_distance(F.transpose(), pixels2[i], pixels1[i]), 2) * inverse_sigma2;
    if (chi2_in_first > settings.inlier_chi2) {
      inlier = false;
    } else {
      score.value += settings.score_chi2 - chi2_in_first;
    }
    score.inlier_count += inlier ? 1 : 0;
    if (inliers != nullptr) {
      (*inliers)[i] = inlier;
    }
  }
  return score;
}

double epipolar_distance(const Eigen::Matrix3d& F, const Eigen::Vector2d& p1,
                         const Eigen::Vector2d& p2) {
  const Eigen::Vector3d line = F * p1.homogeneous();  // (X, Y, Z)
  const double normal_norm = std::hypot(line.x(), line.y());
  if (!(normal_norm > 0.0)) {
    return std::numeric_limits<double>::infinity();
  }
  return std::abs(p2.homogeneous().dot(line)) / normal_norm;
}

std::optional<Eigen::Matrix3d> fundamental_eight_point(std::span<const Eigen::Vector2d> pixels1,
                                                       std::span<const Eigen::Vector2d> pixels2,
                                                       double degeneracy_ratio) {
  if (pixels1.size() != pixels2.size() || pixels1.size() < kEightPointSample) {
    return std::nullopt;
  }
  const Eigen::Matrix3d T1 = hartley_normalisation(pixels1);
  const Eigen::Matrix3d T2 = hartley_normalisation(pixels2);

  // Each pair gives one row of A f = 0 from x2^T F x1 = 0 (f = F row-major). With exactly eight
  // pairs a zero ninth row keeps nine singular values, so the degeneracy test reads s_8 uniformly.
  const auto rows = static_cast<Eigen::Index>(std::max<std::size_t>(pixels1.size(), 9));
  NineColumnSystem A = NineColumnSystem::Zero(rows, 9);
  for (std::size_t i = 0; i < pixels1.size(); ++i) {
    const Eigen::Vector3d x1 = T1 * pixels1[i].homogeneous();
    const Eigen::Vector3d x2 = T2 * pixels2[i].homogeneous();
    const auto r = static_cast<Eigen::Index>(i);
    A.row(r) << x2.x() * x1.x(), x2.x() * x1.y(), x2.x(), x2.y() * x1.x(), x2.y() * x1.y(), x2.y(),
        x1.x(), x1.y(), 1.0;
  }
  const std::optional<Eigen::Matrix3d> F_full = least_squares_null_matrix(A, degeneracy_ratio);
  if (!F_full) {
    return std::nullopt;  // a second null direction: F is not determined
  }

  // Rank 2 (every epipolar line through one epipole): drop the smallest singular value, the
  // closest rank-2 matrix in Frobenius norm.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd_f(*F_full, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d sigma = svd_f.singularValues();
  sigma(2) = 0.0;
  const Eigen::Matrix3d F_normalised =
      svd_f.matrixU() * sigma.asDiagonal() * svd_f.matrixV().transpose();

  Eigen::Matrix3d F = T2.transpose() * F_normalised * T1;  // undo the normalisation
  const double norm = F.norm();
  if (!(norm > 0.0) || !F.allFinite()) {
    return std::nullopt;
  }
  return F / norm;
}

FundamentalResult estimate_fundamental_ransac(std::span<const Eigen::Vector2d> pixels1,
                                              std::span<const Eigen::Vector2d> pixels2,
                                              const FundamentalSettings& settings) {
  FundamentalResult result;
  result.inliers.assign(pixels1.size(), false);
  if (pixels1.size() != pixels2.size() || pixels1.size() < kEightPointSample) {
    return result;
  }

  std::mt19937 rng(settings.ransac.seed);
  const std::size_t n = pixels1.size();
  std::vector<std::size_t> sample;
  std::vector<Eigen::Vector2d> sample1(kEightPointSample);
  std::vector<Eigen::Vector2d> sample2(kEightPointSample);

  std::optional<Eigen::Matrix3d> best_F;
  FundamentalScore best;
  int needed = settings.ransac.max_iterations;
  int iteration = 0;
  while (iteration < needed) {
    ++iteration;
    draw_distinct_indices(rng, n, kEightPointSample, sample);
    for (std::size_t j = 0; j < kEightPointSample; ++j) {
      sample1[j] = pixels1[sample[j]];
      sample2[j] = pixels2[sample[j]];
    }
    const auto F = fundamental_eight_point(sample1, sample2, settings.degeneracy_ratio);
    if (!F) {
      continue;
    }
    const FundamentalScore score = score_fundamental(*F, pixels1, pixels2, settings, nullptr);
    if (!best_F || score.value > best.value) {
      best_F = *F;
      best = score;
      locally_optimise(*best_F, best, pixels1, pixels2, settings);
      needed = required_ransac_iterations(
          static_cast<double>(best.inlier_count) / static_cast<double>(n),
          static_cast<int>(kEightPointSample), settings.ransac.probability,
          settings.ransac.max_iterations);
    }
  }
  result.iterations = iteration;
  if (!best_F) {
    return result;
  }

  result.F = *best_F;
  result.score = best.value;
  result.inlier_count = best.inlier_count;
  score_fundamental(result.F, pixels1, pixels2, settings, &result.inliers);
  result.valid = result.inlier_count >= settings.ransac.min_inliers;
  if (!result.valid) {
    result.F.setZero();
    result.inliers.assign(n, false);
    result.inlier_count = 0;
  }
  return result;
}

}  // namespace stillslam::solve
