/** @brief The NDT pose's covariance as an estimate of the truth (see ndt_covariance_model.h). */
// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's SelfAdjointEigenSolver.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "ndt_covariance_model.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

/** One 3x3 block of the model; returns the number of degenerate directions. */
int calibrateBlock(const Eigen::Matrix3d& registration, double scale, double degenerate_std,
                   double degenerate_variance_std, double added_variance, Eigen::Matrix3d* out) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scale * scale * registration);
  Eigen::Vector3d variances = eigen.eigenvalues();
  int degenerate = 0;
  for (int i = 0; i < 3; ++i) {
    if (variances(i) > degenerate_std * degenerate_std) {
      ++degenerate;
      variances(i) = std::max(variances(i), degenerate_variance_std * degenerate_variance_std);
    }
    variances(i) = std::max(variances(i), 0.0) + added_variance;
  }
  *out = eigen.eigenvectors() * variances.asDiagonal() * eigen.eigenvectors().transpose();
  return degenerate;
}

bool usable(const Matrix6d& c) {
  if (!c.allFinite() || !c.isApprox(c.transpose(), 1e-9)) return false;
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eigen(c, Eigen::EigenvaluesOnly);
  return eigen.info() == Eigen::Success && eigen.eigenvalues().minCoeff() > 0.0;
}

}  // namespace

NdtCovarianceOutcome calibratedNdtCovariance(const Matrix6d& registration_covariance,
                                             double distance_since_anchor_m,
                                             const NdtCovarianceParams& p) {
  NdtCovarianceOutcome out;
  const double distance_m =
      std::isfinite(distance_since_anchor_m) ? std::max(distance_since_anchor_m, 0.0) : 0.0;
  const double position_added =
      std::pow(p.position_floor_m, 2) + std::pow(p.position_drift_per_m * distance_m, 2);
  const double attitude_added = std::pow(p.attitude_floor_deg * kRadPerDeg, 2) +
                                std::pow(p.attitude_drift_deg_per_m * distance_m * kRadPerDeg, 2);
  out.covariance.setZero();
  out.valid = usable(registration_covariance);
  if (!out.valid) {  // nothing measured: every direction degenerate
    out.covariance.topLeftCorner<3, 3>().diagonal().setConstant(
        std::pow(p.degenerate_position_variance_std_m, 2) + position_added);
    out.covariance(2, 2) += p.vertical_floor_m * p.vertical_floor_m;
    out.covariance.bottomRightCorner<3, 3>().diagonal().setConstant(
        std::pow(p.degenerate_attitude_variance_std_deg * kRadPerDeg, 2) + attitude_added);
    out.degenerate_position_directions = out.degenerate_attitude_directions = 3;
    return out;
  }
  Eigen::Matrix3d position, attitude;
  out.degenerate_position_directions = calibrateBlock(
      registration_covariance.topLeftCorner<3, 3>(), p.registration_scale,
      p.degenerate_position_std_m, p.degenerate_position_variance_std_m, position_added, &position);
  out.degenerate_attitude_directions = calibrateBlock(
      registration_covariance.bottomRightCorner<3, 3>(), p.registration_scale,
      p.degenerate_attitude_std_deg * kRadPerDeg,
      p.degenerate_attitude_variance_std_deg * kRadPerDeg, attitude_added, &attitude);
  position(2, 2) += p.vertical_floor_m * p.vertical_floor_m;
  out.covariance.topLeftCorner<3, 3>() = position;
  out.covariance.bottomRightCorner<3, 3>() = attitude;
  return out;
}

}  // namespace ins_ndt_fdie
