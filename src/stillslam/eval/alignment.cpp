#include "stillslam/eval/alignment.hpp"

#include <Eigen/SVD>
#include <string>

#include "stillslam/util/error.hpp"

namespace stillslam {
namespace {

// Umeyama, "Least-squares estimation of transformation parameters between two point patterns",
// PAMI 1991. With estimate_scale = false this is the same rotation evaluate_ate.py's align()
// computes with Horn's SVD formulation: SVD of sum (data_i - mean)(model_i - mean)^T and a
// reflection fix from det(U) det(V).
Sim3 umeyama(const Eigen::Matrix3Xd& model, const Eigen::Matrix3Xd& data, bool estimate_scale) {
  const auto n = static_cast<double>(model.cols());
  const Eigen::Vector3d model_mean = model.rowwise().mean();  // mu_x, eq. (34)
  const Eigen::Vector3d data_mean = data.rowwise().mean();    // mu_y, eq. (35)
  const Eigen::Matrix3Xd model_centred = model.colwise() - model_mean;
  const Eigen::Matrix3Xd data_centred = data.colwise() - data_mean;

  const Eigen::Matrix3d covariance = data_centred * model_centred.transpose() / n;  // eq. (38)
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  // eq. (39)/(43): flip the smallest singular direction when U V^T would be a reflection.
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) {
    s(2) = -1.0;
  }
  const Eigen::Matrix3d rotation =
      svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();  // eq. (40)

  double scale = 1.0;
  if (estimate_scale) {
    const double model_variance = model_centred.squaredNorm() / n;  // sigma_x^2, eq. (36)
    if (!(model_variance > 0.0)) {
      throw Error("sim3 alignment: the estimated positions all coincide, so no scale exists");
    }
    scale = svd.singularValues().dot(s) / model_variance;  // eq. (42)
  }
  const Eigen::Vector3d translation = data_mean - scale * rotation * model_mean;  // eq. (41)
  return Sim3(scale, SE3(rotation, translation));
}

}  // namespace

Alignment parse_alignment(std::string_view name) {
  if (name == "se3") {
    return Alignment::se3;
  }
  if (name == "sim3") {
    return Alignment::sim3;
  }
  if (name == "none") {
    return Alignment::none;
  }
  throw Error("unknown alignment '" + std::string(name) + "' (expected se3, sim3 or none)");
}

std::string_view alignment_name(Alignment alignment) {
  switch (alignment) {
    case Alignment::se3:
      return "se3";
    case Alignment::sim3:
      return "sim3";
    case Alignment::none:
      return "none";
  }
  return "unknown";
}

Sim3 align_positions(const Eigen::Matrix3Xd& model, const Eigen::Matrix3Xd& data,
                     Alignment alignment) {
  if (model.cols() != data.cols()) {
    throw Error("alignment: " + std::to_string(model.cols()) + " estimated positions but " +
                std::to_string(data.cols()) + " ground-truth positions");
  }
  if (alignment == Alignment::none) {
    return Sim3();
  }
  if (model.cols() < 2) {
    throw Error("alignment: at least 2 associated positions are needed, got " +
                std::to_string(model.cols()));
  }
  return umeyama(model, data, alignment == Alignment::sim3);
}

}  // namespace stillslam
