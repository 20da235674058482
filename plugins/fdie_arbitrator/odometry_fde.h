/** @brief FDE for LiDAR odometry (paper §2.4.2): INS/GNSS or INS/GNSS/LiDAR per epoch, integrity.
 */
#pragma once

#include "fdie_checks.h"

#include <ins_ndt_fdie/types.h>

#include <string>

namespace ins_ndt_fdie::fdie {

/**
 * §2.4.2 "compares INS/GNSS and INS/GNSS/LiDAR estimated solution, then outputs the relatively
 * accurate one". Stated here as a test: the NDT (INS/GNSS/LiDAR) pose is used when
 *  1. the NDT result is healthy: registered, converged, NVTL >= min_nvtl, finite pose and a
 *     positive definite covariance, at the INS epoch (|dt| <= max_time_offset_s); and
 *  2. it is consistent with the INS/GNSS pose: d = [p_ndt - p_ins, log(R_ndt R_ins^T)] (m, rad,
 *     map axes) has D^2 = d^T (P_ins + P_ndt)^-1 d <= chi2_6(1 - false_alarm_probability).
 *     Cross-correlation is neglected: the NDT covariance is its Hessian's (the scan against
 *     the map), not the prior's, so the sum over-bounds neither one in a known way.
 * Otherwise the INS/GNSS solution. A failed test means the two disagree beyond their
 * covariances; the INS/GNSS one is kept since NDT's faults (wrong local optimum, drifting
 * height/roll, §2.4) are the ones this scheme is there to exclude.
 */
struct OdometryFdeParams {
  /** Size of the consistency test (probability of excluding a fault-free NDT pose): 1e-3 gives
   *  the threshold chi2_6(0.999) = 22.458. */
  double false_alarm_probability = 1e-3;
  double min_nvtl = 0.7;            ///< NVTL below: unhealthy (P2dNdtParams::min_nvtl's default)
  double max_time_offset_s = 0.05;  ///< [s] |t_ndt - t_ins| above: the two are not comparable
  /**
   * [m] Added in quadrature to each position standard deviation of the NDT covariance before
   * the test (and in the published covariance and protection levels). The Laplace covariance
   * of P2D-NDT treats the points as independent and leaves out the window's own error: on the
   * simulated tunnel_height drive its median std is 1-2 mm against a true error of 0.3-0.5 m,
   * so without a floor the test rejects nearly every scan. 0: the covariance as reported.
   */
  double ndt_position_std_floor_m = 0.0;
  double ndt_attitude_std_floor_deg = 0.0;  ///< [deg] as ndt_position_std_floor_m, per axis
  /**
   * Multiplies the INS/GNSS position standard deviations before the test and the choice (the
   * INS/GNSS solution published keeps its own covariance): the filter's covariance as a model of
   * its real error, which the FDE compares with the NDT's. 1: as reported.
   */
  double ins_position_std_scale = 1.0;
  /**
   * Which of two consistent solutions is output ("the relatively accurate one", §2.4.2):
   * smaller_horizontal_variance: the one whose East-North covariance has the smaller trace
   * (reason ins_more_accurate when that is the INS/GNSS one; the NDT pose still counts as
   * accepted, OdometryFdeResult::ndt_accepted); ndt_when_consistent: always the NDT pose;
   * fused: their covariance-weighted combination (reason fused; both treated as independent).
   */
  std::string choose = "smaller_horizontal_variance";
  /**
   * What ScanMatch::covariance describes. absolute: the NDT pose against the truth.
   * relative_to_prior: the NDT pose's deviation from its INS/GNSS prior; the NDT pose inherits
   * the prior's error (its initial guess, and the window's re-anchoring at unconverged scans),
   * so its error covariance is the INS/GNSS one plus this (used in the choice, the published
   * solution and its protection levels) while the test's P_ins + P_ndt keeps it as it is.
   * Measured on urban_loop (bench/results/fde_calibration_urban_loop.md): the NDT's error
   * correlates 0.7-0.9 with the INS/GNSS error; its height error is the prior's.
   */
  std::string ndt_covariance = "absolute";
  /**
   * Protection levels of the chosen solution, HPL = k_h sigma_major (largest semi-axis of the
   * East-North covariance) and VPL = k_v sigma_up, with SBAS's factors (RTCA DO-229):
   * K_H = 6.0 (precision approach) and K_V = 5.33, i.e. about 1e-9 / 1e-7 of Gaussian tail.
   */
  double horizontal_k = 6.0;
  double vertical_k = 5.33;
  /** [m] Alert limits; the defaults are of the order of the lane-level limits derived for
   *  passenger cars on freeways (Reid et al. 2019: lateral 0.72 m, vertical 1.47 m). */
  double horizontal_alert_limit_m = 0.72;
  double vertical_alert_limit_m = 1.47;

  template <class V>
  void visit(V& v) {
    v.number("false_alarm_probability", false_alarm_probability, 1e-12, 0.5);
    v.number("min_nvtl", min_nvtl, 0.0, 100.0);
    v.number("max_time_offset_s", max_time_offset_s, 0.0, 10.0);
    v.number("ndt_position_std_floor_m", ndt_position_std_floor_m, 0.0, 100.0);
    v.number("ndt_attitude_std_floor_deg", ndt_attitude_std_floor_deg, 0.0, 90.0);
    v.number("ins_position_std_scale", ins_position_std_scale, 0.01, 100.0);
    v.choice("choose", choose, {"smaller_horizontal_variance", "ndt_when_consistent", "fused"});
    v.choice("ndt_covariance", ndt_covariance, {"absolute", "relative_to_prior"});
    v.number("horizontal_k", horizontal_k, 0.1, 100.0);
    v.number("vertical_k", vertical_k, 0.1, 100.0);
    v.number("horizontal_alert_limit_m", horizontal_alert_limit_m, 0.0, 1e4);
    v.number("vertical_alert_limit_m", vertical_alert_limit_m, 0.0, 1e4);
  }
};

/** IntegrityStatus is the package-wide type (include/ins_ndt_fdie/types.h). */

/** HPL/VPL from a position covariance (ENU, m^2) with the params' k-factors and limits. */
IntegrityStatus integrityOf(Time t, const std::string& solution,
                            const Eigen::Matrix3d& position_covariance_enu_m2,
                            const OdometryFdeParams& params);

enum class FdeChoice {
  kInsGnss,       ///< the INS/GNSS solution (NDT excluded)
  kInsGnssLidar,  ///< the NDT pose
  kNone,          ///< neither is usable
};
const char* toString(FdeChoice choice);

struct OdometryFdeResult {
  Time t = 0.0;
  FdeChoice choice = FdeChoice::kNone;
  /**
   * ndt_consistent | ndt_unhealthy (ndt_health says which check) | mahalanobis_test_failed |
   * ins_more_accurate (both consistent, the INS/GNSS covariance the smaller) | time_offset |
   * ins_unusable_ndt_untested (the INS pose or covariance is unusable: NDT kept on its own
   * health) | no_usable_solution
   */
  std::string reason;
  std::string detail;  ///< the numbers behind the reason
  /** ok | not_matched | not_converged:<matcher reason> | low_nvtl | pose_<problem> |
   *  covariance_<problem> */
  std::string ndt_health;
  std::string ins_health;  ///< ok | pose_<problem> | covariance_<problem>
  /** The NDT pose passed every check (healthy and consistent): not excluded, whichever
   *  solution was output. */
  bool ndt_accepted = false;
  bool test_performed = false;
  double test_statistic = 0.0;  ///< D^2 (dimensionless; chi2 with test_dof under no fault)
  double test_threshold = 0.0;
  int test_dof = 6;
  Vector6d difference = Vector6d::Zero();  ///< NDT - INS: [position (m), rotation (rad)], map
  /** The chosen pose; velocity from the INS state; covariance [p v att] with the chosen
   *  solution's position/attitude blocks (NDT's with the std floors) and the INS velocity
   *  block (no cross terms). */
  NavState solution;
  IntegrityStatus integrity;
};

/** Stateless per epoch: evaluate(ins state at the scan time, the scan's NDT result). */
class OdometryFde {
 public:
  explicit OdometryFde(const OdometryFdeParams& params = {});

  OdometryFdeResult evaluate(const NavState& ins, const ScanMatch& ndt) const;

  const OdometryFdeParams& params() const { return params_; }
  double testThreshold() const { return threshold_; }

 private:
  std::string ndtHealth(const ScanMatch& ndt) const;

  OdometryFdeParams params_;
  double threshold_ = 0.0;
};

}  // namespace ins_ndt_fdie::fdie
