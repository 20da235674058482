/** @brief FDE for LiDAR odometry (paper §2.4.2): INS/GNSS or INS/GNSS/LiDAR per epoch, integrity.
 */
#include "odometry_fde.h"

#include "chi2.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>

namespace ins_ndt_fdie::fdie {
namespace {

constexpr const char* kInsName = "ins_gnss";
constexpr const char* kNdtName = "ins_gnss_lidar";

/** [position, attitude error] 6x6 of a NavState's [p v att] 9x9. */
Matrix6d poseCovarianceOf(const NavState& s) {
  Matrix6d c;
  c.topLeftCorner<3, 3>() = s.covariance.topLeftCorner<3, 3>();
  c.topRightCorner<3, 3>() = s.covariance.topRightCorner<3, 3>();
  c.bottomLeftCorner<3, 3>() = s.covariance.bottomLeftCorner<3, 3>();
  c.bottomRightCorner<3, 3>() = s.covariance.bottomRightCorner<3, 3>();
  return c;
}

Eigen::Isometry3d poseOf(const NavState& s) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = s.position_enu_m;
  // A non-unit quaternion is reported by poseProblem (rotation_not_orthonormal), not normalized.
  pose.linear() = s.attitude.toRotationMatrix();
  return pose;
}

NavState ndtSolution(const ScanMatch& ndt, const Matrix6d& ndt_covariance, const NavState& ins) {
  NavState s = ins;
  s.t = ndt.t;
  s.position_enu_m = ndt.body_in_map.translation();
  s.attitude = Eigen::Quaterniond(ndt.body_in_map.linear());
  const Eigen::Matrix3d velocity = ins.covariance.block<3, 3>(3, 3);
  s.covariance.setZero();
  s.covariance.block<3, 3>(0, 0) = ndt_covariance.topLeftCorner<3, 3>();
  s.covariance.block<3, 3>(0, 6) = ndt_covariance.topRightCorner<3, 3>();
  s.covariance.block<3, 3>(6, 0) = ndt_covariance.bottomLeftCorner<3, 3>();
  s.covariance.block<3, 3>(6, 6) = ndt_covariance.bottomRightCorner<3, 3>();
  s.covariance.block<3, 3>(3, 3) = velocity;
  return s;
}

/**
 * The covariance-weighted combination of two consistent pose estimates, treated as independent:
 * x = x_ins + K (x_ndt - x_ins) with K = P_ins (P_ins + P_ndt)^-1 over [position, attitude],
 * P = (I - K) P_ins. Velocity and its covariance stay the INS's.
 */
NavState fusedSolution(const NavState& ins, const Matrix6d& ins_covariance, const ScanMatch& ndt,
                       const Matrix6d& ndt_covariance, const Vector6d& difference) {
  const Matrix6d gain = ins_covariance * (ins_covariance + ndt_covariance).inverse();
  const Vector6d correction = gain * difference;
  const Matrix6d covariance = (Matrix6d::Identity() - gain) * ins_covariance;
  NavState s = ndtSolution(ndt, 0.5 * (covariance + covariance.transpose()), ins);
  s.position_enu_m = ins.position_enu_m + correction.head<3>();
  const Eigen::Vector3d w = correction.tail<3>();
  const Eigen::Matrix3d turn = w.norm() > 0.0
                                   ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix()
                                   : Eigen::Matrix3d::Identity();
  s.attitude = Eigen::Quaterniond(turn * ins.attitude.toRotationMatrix());
  return s;
}

}  // namespace

const char* toString(FdeChoice choice) {
  switch (choice) {
    case FdeChoice::kInsGnss:
      return kInsName;
    case FdeChoice::kInsGnssLidar:
      return kNdtName;
    case FdeChoice::kNone:
      return "none";
  }
  return "unknown";
}

IntegrityStatus integrityOf(Time t, const std::string& solution,
                            const Eigen::Matrix3d& position_covariance_enu_m2,
                            const OdometryFdeParams& params) {
  IntegrityStatus status;
  status.t = t;
  status.solution = solution;
  status.horizontal_alert_limit_m = params.horizontal_alert_limit_m;
  status.vertical_alert_limit_m = params.vertical_alert_limit_m;
  const std::string problem = covarianceProblem(position_covariance_enu_m2);
  if (!problem.empty()) {
    status.reason = "position_covariance_" + problem;
    return status;
  }
  // The largest semi-axis of the East-North error ellipse: sigma_major^2 is the larger
  // eigenvalue of the 2x2 block, (a + b)/2 + sqrt(((a - b)/2)^2 + c^2).
  const double a = position_covariance_enu_m2(0, 0), b = position_covariance_enu_m2(1, 1);
  const double c = position_covariance_enu_m2(0, 1);
  const double sigma_major_m = std::sqrt(0.5 * (a + b) + std::hypot(0.5 * (a - b), c));
  const double sigma_up_m = std::sqrt(position_covariance_enu_m2(2, 2));
  status.available = true;
  status.reason = "ok";
  status.horizontal_protection_level_m = params.horizontal_k * sigma_major_m;
  status.vertical_protection_level_m = params.vertical_k * sigma_up_m;
  status.horizontal_alert = status.horizontal_protection_level_m > params.horizontal_alert_limit_m;
  status.vertical_alert = status.vertical_protection_level_m > params.vertical_alert_limit_m;
  return status;
}

OdometryFde::OdometryFde(const OdometryFdeParams& params)
    : params_(params), threshold_(ins::chi2Quantile(1.0 - params.false_alarm_probability, 6)) {}

std::string OdometryFde::ndtHealth(const ScanMatch& ndt) const {
  if (!ndt.matched) return "not_matched";
  if (!ndt.converged) return "not_converged:" + ndt.reason;
  if (!(ndt.nvtl >= params_.min_nvtl)) return "low_nvtl";
  const std::string pose_problem = poseProblem(ndt.body_in_map);
  if (!pose_problem.empty()) return "pose_" + pose_problem;
  const std::string covariance_problem = covarianceProblem(ndt.covariance);
  if (!covariance_problem.empty()) return "covariance_" + covariance_problem;
  return "ok";
}

OdometryFdeResult OdometryFde::evaluate(const NavState& ins, const ScanMatch& ndt) const {
  OdometryFdeResult r;
  r.t = ndt.t;
  r.test_threshold = threshold_;
  r.ndt_health = ndtHealth(ndt);
  const Eigen::Isometry3d ins_pose = poseOf(ins);
  Matrix6d ins_covariance = poseCovarianceOf(ins);
  const double k = params_.ins_position_std_scale;
  ins_covariance.topLeftCorner<3, 3>() *= k * k;
  ins_covariance.topRightCorner<3, 3>() *= k;
  ins_covariance.bottomLeftCorner<3, 3>() *= k;
  const std::string ins_pose_problem =
      std::isfinite(ins.t) ? poseProblem(ins_pose) : std::string("stamp_not_finite");
  const std::string ins_covariance_problem = covarianceProblem(ins_covariance);
  r.ins_health = !ins_pose_problem.empty()         ? "pose_" + ins_pose_problem
                 : !ins_covariance_problem.empty() ? "covariance_" + ins_covariance_problem
                                                   : "ok";
  const bool ndt_ok = r.ndt_health == "ok";
  Vector6d floor_variance;
  floor_variance.head<3>().setConstant(std::pow(params_.ndt_position_std_floor_m, 2));
  floor_variance.tail<3>().setConstant(
      std::pow(params_.ndt_attitude_std_floor_deg * M_PI / 180.0, 2));
  // What the test compares (the NDT's deviation beyond the INS/GNSS error) and what the NDT
  // pose's error is: the same unless the NDT covariance is relative to its prior, whose error
  // the NDT pose carries on top (OdometryFdeParams::ndt_covariance).
  const Matrix6d test_ndt_covariance = ndt.covariance + Matrix6d(floor_variance.asDiagonal());
  const Matrix6d ndt_covariance = params_.ndt_covariance == "relative_to_prior"
                                      ? Matrix6d(test_ndt_covariance + ins_covariance)
                                      : test_ndt_covariance;
  const bool ins_pose_ok = ins_pose_problem.empty();

  auto choose = [&](FdeChoice choice, const std::string& reason, const std::string& detail) {
    r.choice = choice;
    r.reason = reason;
    r.detail = detail;
    if (choice == FdeChoice::kInsGnssLidar) {
      r.solution = ndtSolution(ndt, ndt_covariance, ins);
      r.integrity = integrityOf(r.t, kNdtName, ndt_covariance.topLeftCorner<3, 3>(), params_);
    } else if (choice == FdeChoice::kInsGnss) {
      r.solution = ins;
      r.integrity = integrityOf(ins.t, kInsName, ins.covariance.topLeftCorner<3, 3>(), params_);
    } else {
      r.integrity.t = r.t;
      r.integrity.reason = "no_solution";
      r.integrity.horizontal_alert_limit_m = params_.horizontal_alert_limit_m;
      r.integrity.vertical_alert_limit_m = params_.vertical_alert_limit_m;
    }
    return r;
  };

  if (!ins_pose_ok || !ins_covariance_problem.empty()) {
    if (ndt_ok) {
      r.ndt_accepted = true;
      return choose(FdeChoice::kInsGnssLidar, "ins_unusable_ndt_untested", r.ins_health);
    }
    if (ins_pose_ok)  // an INS pose without a usable covariance still beats no solution
      return choose(FdeChoice::kInsGnss, "ndt_unhealthy",
                    "ndt " + r.ndt_health + ", ins " + r.ins_health);
    return choose(FdeChoice::kNone, "no_usable_solution",
                  "ndt " + r.ndt_health + ", ins " + r.ins_health);
  }
  if (!ndt_ok) return choose(FdeChoice::kInsGnss, "ndt_unhealthy", "ndt " + r.ndt_health);
  const double time_offset_s = ndt.t - ins.t;
  if (!(std::abs(time_offset_s) <= params_.max_time_offset_s))
    return choose(FdeChoice::kInsGnss, "time_offset",
                  format("ndt - ins = %.4g s > %.4g s", time_offset_s, params_.max_time_offset_s));

  r.difference.head<3>() = ndt.body_in_map.translation() - ins_pose.translation();
  r.difference.tail<3>() = rotationDifferenceMap(ndt.body_in_map.linear(), ins_pose.linear());
  const Matrix6d combined = ins_covariance + test_ndt_covariance;  // PD: both are
  const Eigen::LLT<Matrix6d> llt(combined);
  if (llt.info() != Eigen::Success)
    return choose(FdeChoice::kInsGnss, "combined_covariance_not_positive_definite", "");
  r.test_performed = true;
  r.test_statistic = r.difference.dot(llt.solve(r.difference));
  const std::string numbers =
      format("D^2 = %.4g, threshold %.4g (chi2, 6 dof, alpha %.3g)", r.test_statistic, threshold_,
             params_.false_alarm_probability) +
      format(", |dp| = %.4g m, |dtheta| = %.4g deg", r.difference.head<3>().norm(),
             r.difference.tail<3>().norm() * 180.0 / M_PI);
  if (!(r.test_statistic <= threshold_))
    return choose(FdeChoice::kInsGnss, "mahalanobis_test_failed", numbers);
  r.ndt_accepted = true;
  const double ins_horizontal = ins_covariance.topLeftCorner<2, 2>().trace();
  const double ndt_horizontal = ndt_covariance.topLeftCorner<2, 2>().trace();
  const std::string variances = format(", horizontal std ins %.3g m, ndt %.3g m",
                                       std::sqrt(ins_horizontal), std::sqrt(ndt_horizontal));
  if (params_.choose == "smaller_horizontal_variance" && ins_horizontal < ndt_horizontal)
    return choose(FdeChoice::kInsGnss, "ins_more_accurate", numbers + variances);
  if (params_.choose == "fused") {
    choose(FdeChoice::kInsGnssLidar, "fused", numbers + variances);
    r.solution = fusedSolution(ins, ins_covariance, ndt, ndt_covariance, r.difference);
    r.integrity = integrityOf(r.t, kNdtName, r.solution.covariance.topLeftCorner<3, 3>(), params_);
    return r;
  }
  return choose(FdeChoice::kInsGnssLidar, "ndt_consistent", numbers + variances);
}

}  // namespace ins_ndt_fdie::fdie
