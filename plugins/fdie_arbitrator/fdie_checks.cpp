/** @brief Input checks and attitude helpers shared by the FDIE arbitrator's FDI and FDE. */
// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's dynamic-size
// SelfAdjointEigenSolver; it is raised where Eigen/Core is included, so it is silenced here.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "fdie_checks.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ins_ndt_fdie::fdie {

std::string poseProblem(const Eigen::Isometry3d& pose) {
  if (!pose.matrix().allFinite()) return "not_finite";
  const Eigen::Matrix3d r = pose.linear();
  const double orthonormality_error = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  if (orthonormality_error > 1e-6 || std::abs(r.determinant() - 1.0) > 1e-6)
    return "rotation_not_orthonormal";
  return "";
}

std::string covarianceProblem(const Eigen::MatrixXd& covariance) {
  if (covariance.rows() == 0 || covariance.rows() != covariance.cols()) return "not_square";
  if (!covariance.allFinite()) return "not_finite";
  if ((covariance.diagonal().array() < 0.0).any()) return "unknown";
  const double largest = covariance.cwiseAbs().maxCoeff();
  if ((covariance - covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * largest)
    return "not_symmetric";
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(covariance, Eigen::EigenvaluesOnly);
  if (eigen.info() != Eigen::Success) return "not_positive_definite";
  const double smallest = eigen.eigenvalues()(0);
  const double biggest = eigen.eigenvalues()(eigen.eigenvalues().size() - 1);
  if (!(smallest > 0.0) || smallest <= 1e-15 * biggest) return "not_positive_definite";
  return "";
}

double wrapAngle(double angle_rad) {
  const double wrapped = std::atan2(std::sin(angle_rad), std::cos(angle_rad));
  return wrapped <= -M_PI ? M_PI : wrapped;
}

double rollOf(const Eigen::Matrix3d& body_to_map) {
  return std::atan2(body_to_map(2, 1), body_to_map(2, 2));
}

Eigen::Matrix3d withRoll(const Eigen::Matrix3d& body_to_map, double roll_rad) {
  // R Rx(-roll) = Rz(yaw) Ry(pitch): the roll removed, then the new one applied.
  const double old_roll = rollOf(body_to_map);
  const Eigen::Matrix3d yaw_pitch =
      body_to_map * Eigen::AngleAxisd(-old_roll, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return yaw_pitch * Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

Eigen::RowVector3d rollJacobianMapError(const Eigen::Matrix3d& body_to_map) {
  const double roll = rollOf(body_to_map);
  const double pitch = std::asin(std::clamp(-body_to_map(2, 0), -1.0, 1.0));
  const Eigen::RowVector3d body_rate_weights(1.0, std::sin(roll) * std::tan(pitch),
                                             std::cos(roll) * std::tan(pitch));
  return body_rate_weights * body_to_map.transpose();
}

Eigen::Vector3d rotationDifferenceMap(const Eigen::Matrix3d& to, const Eigen::Matrix3d& from) {
  const Eigen::AngleAxisd difference(Eigen::Matrix3d(to * from.transpose()));
  return difference.angle() * difference.axis();
}

std::string format(const char* fmt, double a, double b, double c) {
  char text[256];
  std::snprintf(text, sizeof(text), fmt, a, b, c);
  return text;
}

std::string priorUnusableWhy(const std::string& pose_problem, const Eigen::MatrixXd& covariance,
                             double prior_std, double max_std, const std::string& std_text) {
  if (!pose_problem.empty()) return "prior pose " + pose_problem;
  if (max_std > 0.0 && std::isnan(prior_std))
    return "prior covariance " + covarianceProblem(covariance);
  if (max_std > 0.0 && prior_std > max_std) return std_text;
  return "";
}

}  // namespace ins_ndt_fdie::fdie
