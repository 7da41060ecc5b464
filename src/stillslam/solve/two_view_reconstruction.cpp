#include "stillslam/solve/two_view_reconstruction.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <tbb/parallel_invoke.h>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "stillslam/solve/fundamental_score.hpp"
#include "stillslam/solve/homography_ransac.hpp"
#include "stillslam/solve/shared_samples.hpp"
#include "stillslam/solve/triangulation.hpp"

namespace stillslam::solve {
namespace {

constexpr std::size_t kSampleSize = 8;  // the 8-point F; the DLT H takes the same eight pairs
// Rays closer than this (about 0.36 degrees) leave the depth undetermined: such a pair counts as
// consistent with the motion even behind a camera, but gives no point (ORB-SLAM2's CheckRT).
constexpr double kParallelRaysCosine = 0.99998;
constexpr std::size_t kParallaxRank = 50;
constexpr int kReconstructionRefitRounds = 3;

struct ModelFit {
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Zero();
  double score = 0.0;
  bool valid = false;
};

// The best sample's model, then refit by least squares on its inliers while that raises the
// score (local optimisation, Chum, Matas, Kittler 2003, as estimate_fundamental_ransac does): a
// minimal sample fits its own noise exactly, and with 1 px noise the motion recovered from it
// reprojects too many of its inliers outside the gate for the checks below to accept it.
// score(model, inliers) fills `inliers` when it is not null.
template <typename Fit, typename Score>
ModelFit best_of(const std::vector<std::vector<std::size_t>>& samples,
                 std::span<const Eigen::Vector2d> pixels1, std::span<const Eigen::Vector2d> pixels2,
                 Fit&& fit, Score&& score) {
  std::vector<Eigen::Vector2d> sample1(kSampleSize);
  std::vector<Eigen::Vector2d> sample2(kSampleSize);
  const auto best = best_model_of_samples<Eigen::Matrix3d>(
      samples,
      [&](const std::vector<std::size_t>& sample) {
        for (std::size_t j = 0; j < kSampleSize; ++j) {
          sample1[j] = pixels1[sample[j]];
          sample2[j] = pixels2[sample[j]];
        }
        return fit(sample1, sample2);
      },
      [&](const Eigen::Matrix3d& model) { return score(model, nullptr); });
  if (!best) {
    return {};
  }
  ModelFit result{best->first, best->second, true};
  std::vector<bool> inliers(pixels1.size(), false);
  for (int round = 0; round < kReconstructionRefitRounds; ++round) {
    score(result.matrix, &inliers);
    std::vector<Eigen::Vector2d> inlier1;
    std::vector<Eigen::Vector2d> inlier2;
    for (std::size_t i = 0; i < pixels1.size(); ++i) {
      if (inliers[i]) {
        inlier1.push_back(pixels1[i]);
        inlier2.push_back(pixels2[i]);
      }
    }
    const std::optional<Eigen::Matrix3d> refit = fit(inlier1, inlier2);
    if (!refit) {
      break;
    }
    const double refit_score = score(*refit, nullptr);
    if (!(refit_score > result.score)) {
      break;
    }
    result.matrix = *refit;
    result.score = refit_score;
  }
  return result;
}

MotionHypothesis hypothesis(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  return {R, t.normalized()};
}

}  // namespace

std::vector<MotionHypothesis> decompose_homography(const Eigen::Matrix3d& H21,
                                                   const Eigen::Matrix3d& K) {
  const Eigen::Matrix3d A = K.inverse() * H21 * K;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  const Eigen::Vector3d w = svd.singularValues();
  const double s = U.determinant() * V.determinant();
  const double d1 = w(0);
  const double d2 = w(1);
  const double d3 = w(2);
  if (d1 / d2 < 1.00001 || d2 / d3 < 1.00001) {
    return {};
  }
  // Faugeras' cases d' = d2 and d' = -d2, each with four sign combinations of (x1, x3).
  const double d1s = d1 * d1;
  const double d2s = d2 * d2;
  const double d3s = d3 * d3;
  const double aux1 = std::sqrt((d1s - d2s) / (d1s - d3s));
  const double aux3 = std::sqrt((d2s - d3s) / (d1s - d3s));
  const std::array<double, 4> x1{aux1, aux1, -aux1, -aux1};
  const std::array<double, 4> x3{aux3, -aux3, aux3, -aux3};
  std::vector<MotionHypothesis> hypotheses;
  hypotheses.reserve(8);

  const double sin_theta_abs = std::sqrt((d1s - d2s) * (d2s - d3s)) / ((d1 + d3) * d2);
  const double cos_theta = (d2s + d1 * d3) / ((d1 + d3) * d2);
  const std::array<double, 4> sin_theta{sin_theta_abs, -sin_theta_abs, -sin_theta_abs,
                                        sin_theta_abs};
  for (std::size_t i = 0; i < 4; ++i) {
    Eigen::Matrix3d Rp;
    Rp << cos_theta, 0, -sin_theta[i], 0, 1, 0, sin_theta[i], 0, cos_theta;
    const Eigen::Vector3d tp = Eigen::Vector3d(x1[i], 0, -x3[i]) * (d1 - d3);
    hypotheses.push_back(hypothesis(s * U * Rp * V.transpose(), U * tp));
  }

  const double sin_phi_abs = std::sqrt((d1s - d2s) * (d2s - d3s)) / ((d1 - d3) * d2);
  const double cos_phi = (d1 * d3 - d2s) / ((d1 - d3) * d2);
  const std::array<double, 4> sin_phi{sin_phi_abs, -sin_phi_abs, -sin_phi_abs, sin_phi_abs};
  for (std::size_t i = 0; i < 4; ++i) {
    Eigen::Matrix3d Rp;
    Rp << cos_phi, 0, sin_phi[i], 0, -1, 0, sin_phi[i], 0, -cos_phi;
    const Eigen::Vector3d tp = Eigen::Vector3d(x1[i], 0, x3[i]) * (d1 + d3);
    hypotheses.push_back(hypothesis(s * U * Rp * V.transpose(), U * tp));
  }
  return hypotheses;
}

std::array<MotionHypothesis, 4> decompose_essential(const Eigen::Matrix3d& E21) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(E21, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  Eigen::Matrix3d W;
  W << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const auto proper = [](Eigen::Matrix3d R) {
    if (R.determinant() < 0.0) {
      R = -R;
    }
    return R;
  };
  const Eigen::Matrix3d R1 = proper(U * W * V.transpose());
  const Eigen::Matrix3d R2 = proper(U * W.transpose() * V.transpose());
  const Eigen::Vector3d t = U.col(2).normalized();
  return {MotionHypothesis{R1, t}, MotionHypothesis{R2, t}, MotionHypothesis{R1, -t},
          MotionHypothesis{R2, -t}};
}

HypothesisCheck check_motion(const MotionHypothesis& motion,
                             std::span<const Eigen::Vector2d> pixels1,
                             std::span<const Eigen::Vector2d> pixels2, const std::vector<bool>& use,
                             const PinholeCamera& camera, const TwoViewSettings& settings) {
  HypothesisCheck check;
  check.points.assign(pixels1.size(), std::nullopt);
  const SE3 second(motion.R, motion.t);
  const Eigen::Vector3d centre2 = -motion.R.transpose() * motion.t;
  const double max_error2 = settings.reprojection_chi2 * settings.sigma_px * settings.sigma_px;
  std::vector<double> cosines;
  for (std::size_t i = 0; i < pixels1.size(); ++i) {
    if (!use[i]) {
      continue;
    }
    const auto point =
        triangulate_linear(camera, {SE3(), pixels1[i]}, camera, {second, pixels2[i]});
    if (!point) {
      continue;
    }
    const Eigen::Vector3d ray1 = *point;
    const Eigen::Vector3d ray2 = *point - centre2;
    const double cosine = ray1.dot(ray2) / (ray1.norm() * ray2.norm());
    const Eigen::Vector3d in_second = second * *point;
    // Behind a camera is only tolerated where the rays are too close to parallel to tell.
    if ((point->z() <= 0.0 || in_second.z() <= 0.0) && cosine < kParallelRaysCosine) {
      continue;
    }
    if ((camera.project(*point) - pixels1[i]).squaredNorm() > max_error2 ||
        (camera.project(in_second) - pixels2[i]).squaredNorm() > max_error2) {
      continue;
    }
    cosines.push_back(cosine);
    ++check.good;
    if (cosine < kParallelRaysCosine) {
      check.points[i] = *point;
    }
  }
  if (!cosines.empty()) {
    std::sort(cosines.begin(), cosines.end());
    const double cosine = cosines[std::min(kParallaxRank, cosines.size() - 1)];
    check.parallax_deg = std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  }
  return check;
}

std::string_view failure_name(TwoViewFailure failure) {
  switch (failure) {
    case TwoViewFailure::none:
      return "none";
    case TwoViewFailure::too_few_pairs:
      return "too_few_pairs";
    case TwoViewFailure::no_model:
      return "no_model";
    case TwoViewFailure::decomposition:
      return "decomposition";
    case TwoViewFailure::too_few_points:
      return "too_few_points";
    case TwoViewFailure::ambiguous:
      return "ambiguous";
    case TwoViewFailure::too_little_parallax:
      return "too_little_parallax";
  }
  return "unknown";
}

TwoViewReconstruction reconstruct_two_view(std::span<const Eigen::Vector2d> pixels1,
                                           std::span<const Eigen::Vector2d> pixels2,
                                           const PinholeCamera& camera,
                                           const TwoViewSettings& settings) {
  TwoViewReconstruction result;
  const std::size_t n = pixels1.size();
  if (n != pixels2.size() || n < kSampleSize) {
    return result;
  }
  std::mt19937 rng(settings.seed);
  const auto samples = draw_sample_sets(rng, n, kSampleSize, settings.ransac_iterations);
  HomographyScoring homography_scoring;
  homography_scoring.sigma_px = settings.sigma_px;
  FundamentalSettings fundamental_scoring;
  fundamental_scoring.sigma_px = settings.sigma_px;

  // The two RANSACs read the same samples and nothing else in common: run them at once.
  ModelFit homography;
  ModelFit fundamental;
  tbb::parallel_invoke(
      [&] {
        homography = best_of(
            samples, pixels1, pixels2,
            [](std::span<const Eigen::Vector2d> a, std::span<const Eigen::Vector2d> b) {
              return homography_dlt(a, b);
            },
            [&](const Eigen::Matrix3d& H, std::vector<bool>* inliers) {
              return score_homography(H, pixels1, pixels2, homography_scoring, inliers).value;
            });
      },
      [&] {
        fundamental = best_of(
            samples, pixels1, pixels2,
            [](std::span<const Eigen::Vector2d> a, std::span<const Eigen::Vector2d> b) {
              return fundamental_eight_point(a, b);
            },
            [&](const Eigen::Matrix3d& F, std::vector<bool>* inliers) {
              return score_fundamental(F, pixels1, pixels2, fundamental_scoring, inliers).value;
            });
      });
  if (!homography.valid && !fundamental.valid) {
    result.failure = TwoViewFailure::no_model;
    return result;
  }
  result.homography_score = homography.score;
  result.fundamental_score = fundamental.score;
  const double total = homography.score + fundamental.score;
  result.homography_ratio = total > 0.0 ? homography.score / total : (homography.valid ? 1.0 : 0.0);
  result.model = fundamental.valid && (!homography.valid ||
                                       !(result.homography_ratio > settings.homography_ratio))
                     ? TwoViewModel::fundamental
                     : TwoViewModel::homography;

  const Eigen::Matrix3d K = camera.intrinsic_matrix_eigen();
  std::vector<bool> inliers(n, false);
  std::vector<MotionHypothesis> hypotheses;
  if (result.model == TwoViewModel::homography) {
    result.model_inliers =
        score_homography(homography.matrix, pixels1, pixels2, homography_scoring, &inliers)
            .inlier_count;
    hypotheses = decompose_homography(homography.matrix, K);
  } else {
    result.model_inliers =
        score_fundamental(fundamental.matrix, pixels1, pixels2, fundamental_scoring, &inliers)
            .inlier_count;
    const auto essential = decompose_essential(K.transpose() * fundamental.matrix * K);
    hypotheses.assign(essential.begin(), essential.end());
  }
  if (hypotheses.empty()) {
    result.failure = TwoViewFailure::decomposition;
    return result;
  }

  std::vector<HypothesisCheck> checks;
  checks.reserve(hypotheses.size());
  std::size_t best = 0;
  for (std::size_t h = 0; h < hypotheses.size(); ++h) {
    checks.push_back(check_motion(hypotheses[h], pixels1, pixels2, inliers, camera, settings));
    if (checks[h].good > checks[best].good) {
      best = h;
    }
  }
  const int best_good = checks[best].good;
  int second_good = 0;
  int similar = 0;
  for (std::size_t h = 0; h < checks.size(); ++h) {
    if (h != best) {
      second_good = std::max(second_good, checks[h].good);
    }
    similar += checks[h].good > settings.fundamental_similar_fraction * best_good ? 1 : 0;
  }
  const double min_good = std::max(settings.min_good_fraction * result.model_inliers,
                                   static_cast<double>(settings.min_triangulated));
  const bool ambiguous = result.model == TwoViewModel::homography
                             ? !(second_good < settings.homography_second_best_fraction * best_good)
                             : similar > 1;
  if (best_good < min_good) {
    result.failure = TwoViewFailure::too_few_points;
  } else if (ambiguous) {
    result.failure = TwoViewFailure::ambiguous;
  } else if (checks[best].parallax_deg < settings.min_parallax_deg) {
    result.failure = TwoViewFailure::too_little_parallax;
  } else {
    result.failure = TwoViewFailure::none;
  }
  result.parallax_deg = checks[best].parallax_deg;
  if (!result.success()) {
    return result;
  }
  result.T_second_first = SE3(hypotheses[best].R, hypotheses[best].t);
  result.points = std::move(checks[best].points);
  result.triangulated = static_cast<int>(std::count_if(
      result.points.begin(), result.points.end(), [](const auto& p) { return p.has_value(); }));
  return result;
}

}  // namespace stillslam::solve
