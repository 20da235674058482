/** @brief The NDT pose's covariance as an estimate of the truth (what the FDE tests), from the
 * registration's Laplace covariance, the window's drift since it was anchored and floors. */
#pragma once

#include <ins_ndt_fdie/types.h>

namespace ins_ndt_fdie {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

/**
 * The Laplace covariance of a registration (ScanMatch::registration_covariance) is the error of
 * the scan relative to the window's scans, with every point independent: millimetres. The pose
 * against the truth also carries the window's own error, which is the prior's error where the
 * window was anchored (its first scan enters at the prior) plus the odometry drift since. Per
 * axis group (position, attitude), in the eigenbasis of the scaled registration covariance:
 *   variance_i = max(scale^2 lambda_i, degenerate variance if lambda_i is degenerate)
 *                + floor^2 + (drift_per_m * distance since the window was anchored)^2
 * and vertical_floor^2 on the up axis.
 * A direction is degenerate when its scaled registration std exceeds degenerate_std (the
 * Hessian hardly constrains it: a tunnel's or a feature-poor road's along-track direction):
 * the pose there is the guess's, not a measurement, and gets a large variance instead of a
 * confident wrong value.
 */
struct NdtCovarianceParams {
  double registration_scale = 3.0;   ///< std multiplier of the Laplace covariance
  double position_floor_m = 0.10;    ///< [m] std added in quadrature on every axis
  double attitude_floor_deg = 0.10;  ///< [deg] as position_floor_m
  /** [m] std added in quadrature on the up axis only (beside position_floor_m): the NDT's
   *  height against its prior wanders more than its horizontal position (ramps, the ground's
   *  few height-only points; measured in bench/results/fde_calibration_urban_loop.md). */
  double vertical_floor_m = 0.0;
  double position_drift_per_m = 0.002;       ///< [m/m] std growth with distance since the anchor
  double attitude_drift_deg_per_m = 0.0005;  ///< [deg/m] as position_drift_per_m
  double degenerate_position_std_m = 0.05;   ///< [m] scaled registration std above: degenerate
  double degenerate_attitude_std_deg = 0.5;  ///< [deg] as degenerate_position_std_m
  double degenerate_position_variance_std_m = 5.0;    ///< [m] std of a degenerate direction
  double degenerate_attitude_variance_std_deg = 5.0;  ///< [deg] as the position one

  template <class V>
  void visit(V& v) {
    v.number("registration_scale", registration_scale, 1e-3, 1e4);
    v.number("position_floor_m", position_floor_m, 0.0, 100.0);
    v.number("attitude_floor_deg", attitude_floor_deg, 0.0, 90.0);
    v.number("vertical_floor_m", vertical_floor_m, 0.0, 100.0);
    v.number("position_drift_per_m", position_drift_per_m, 0.0, 1.0);
    v.number("attitude_drift_deg_per_m", attitude_drift_deg_per_m, 0.0, 1.0);
    v.number("degenerate_position_std_m", degenerate_position_std_m, 1e-6, 1e3);
    v.number("degenerate_attitude_std_deg", degenerate_attitude_std_deg, 1e-6, 180.0);
    v.number("degenerate_position_variance_std_m", degenerate_position_variance_std_m, 0.0, 1e4);
    v.number("degenerate_attitude_variance_std_deg", degenerate_attitude_variance_std_deg, 0.0,
             180.0);
  }
};

/** What the model made of one registration. */
struct NdtCovarianceOutcome {
  Matrix6d covariance = Matrix6d::Identity();  ///< [v w], map axes (m^2, rad^2)
  int degenerate_position_directions = 0;
  int degenerate_attitude_directions = 0;
  bool valid = false;  ///< false: the registration covariance was not finite and symmetric PD
};

/**
 * The calibrated covariance of a registration. A registration covariance that is not finite
 * or not positive definite gives valid false and every direction degenerate (never a small
 * variance).
 */
NdtCovarianceOutcome calibratedNdtCovariance(const Matrix6d& registration_covariance,
                                             double distance_since_anchor_m,
                                             const NdtCovarianceParams& params);

}  // namespace ins_ndt_fdie
