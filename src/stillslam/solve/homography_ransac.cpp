#include "stillslam/solve/homography_ransac.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "stillslam/solve/linear_two_view.hpp"

namespace stillslam::solve {
namespace {

constexpr std::size_t kFourPointSample = 4;

// Squared distance between `to` and `from` mapped by H, or infinity when H sends `from` to
// infinity.
double squared_transfer_error(const Eigen::Matrix3d& H, const Eigen::Vector2d& from,
                              const Eigen::Vector2d& to) {
  const Eigen::Vector3d mapped = H * from.homogeneous();
  if (!(std::abs(mapped.z()) > 0.0)) {
    return std::numeric_limits<double>::infinity();
  }
  return (mapped.hnormalized() - to).squaredNorm();
}

}  // namespace

std::optional<Eigen::Matrix3d> homography_dlt(std::span<const Eigen::Vector2d> pixels1,
                                              std::span<const Eigen::Vector2d> pixels2,
                                              double degeneracy_ratio) {
  if (pixels1.size() != pixels2.size() || pixels1.size() < kFourPointSample) {
    return std::nullopt;
  }
  const Eigen::Matrix3d T1 = hartley_normalisation(pixels1);
  const Eigen::Matrix3d T2 = hartley_normalisation(pixels2);
  // Two rows of A h = 0 per pair from x2 cross (H x1) = 0 (h = H row-major). Four pairs give
  // eight rows: a zero ninth keeps nine singular values, so the degeneracy test reads s_8.
  const auto rows = static_cast<Eigen::Index>(std::max<std::size_t>(2 * pixels1.size(), 9));
  NineColumnSystem A = NineColumnSystem::Zero(rows, 9);
  for (std::size_t i = 0; i < pixels1.size(); ++i) {
    const Eigen::Vector3d x1 = T1 * pixels1[i].homogeneous();
    const Eigen::Vector3d x2 = T2 * pixels2[i].homogeneous();
    const auto r = static_cast<Eigen::Index>(2 * i);
    A.row(r) << 0.0, 0.0, 0.0, -x1.x(), -x1.y(), -1.0, x2.y() * x1.x(), x2.y() * x1.y(), x2.y();
    A.row(r + 1) << x1.x(), x1.y(), 1.0, 0.0, 0.0, 0.0, -x2.x() * x1.x(), -x2.x() * x1.y(), -x2.x();
  }
  const std::optional<Eigen::Matrix3d> H_normalised =
      least_squares_null_matrix(A, degeneracy_ratio);
  if (!H_normalised) {
    return std::nullopt;
  }
  const Eigen::Matrix3d H = T2.inverse() * *H_normalised * T1;  // undo the normalisation
  const double norm = H.norm();
  if (!(norm > 0.0) || !H.allFinite() || !(std::abs(H.determinant()) > 0.0)) {
    return std::nullopt;
  }
  return H / norm;
}

HomographyScore score_homography(const Eigen::Matrix3d& H, std::span<const Eigen::Vector2d> pixels1,
                                 std::span<const Eigen::Vector2d> pixels2,
                                 const HomographyScoring& scoring, std::vector<bool>* inliers) {
  const Eigen::Matrix3d H_inverse = H.inverse();
  const double inverse_sigma2 = 1.0 / (scoring.sigma_px * scoring.sigma_px);
  HomographyScore score;
  for (std::size_t i = 0; i < pixels1.size(); ++i) {
    bool inlier = true;
    for (const double chi2 :
         {squared_transfer_error(H, pixels1[i], pixels2[i]) * inverse_sigma2,
          squared_transfer_error(H_inverse, pixels2[i], pixels1[i]) * inverse_sigma2}) {
      if (chi2 > scoring.inlier_chi2) {
        inlier = false;
      } else {
        score.value += scoring.score_chi2 - chi2;
      }
    }
    score.inlier_count += inlier ? 1 : 0;
    if (inliers != nullptr) {
      (*inliers)[i] = inlier;
    }
  }
  return score;
}

}  // namespace stillslam::solve
