/** @brief Nominal INS state (geodetic, NED, FRD->NED attitude, IMU errors), error algebra. */
#pragma once

#include <ins_ndt_fdie/types.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ins_ndt_fdie::ins {

/** The paper's eq. 1: [dr dv dphi ba bg sa sg], 3 each. */
constexpr int kPaperStateCount = 21;
/**
 * Six states beyond the paper: the vehicle-speed scale factor (index 21), the pitch and yaw
 * misalignment of the IMU in the vehicle (22, 23: the boresight error of the configured
 * imu_mounting_rpy_deg) and the time-correlated part of the GNSS position error (24-26, NED:
 * multipath that changes over tens of seconds, a first-order Gauss-Markov process). Only the
 * vehicle speed and NHC updates observe the first three, only GNSS fixes the last three;
 * without those updates, or with zero initial variance and zero noise (the defaults of the
 * speed scale's and the GNSS error's parameters), they are uncorrelated with the other states
 * and inert, so the filter is the paper's 21-state EKF.
 */
constexpr int kStateCount = 27;

/** First index of each 3-vector block of the error state. */
struct StateIndex {
  static constexpr int kPosition = 0;     ///< NED position error [m]
  static constexpr int kVelocity = 3;     ///< NED velocity error [m/s]
  static constexpr int kAttitude = 6;     ///< NED small-angle attitude error [rad]
  static constexpr int kAccelBias = 9;    ///< body FRD [m/s²]
  static constexpr int kGyroBias = 12;    ///< body FRD [rad/s]
  static constexpr int kAccelScale = 15;  ///< fraction
  static constexpr int kGyroScale = 18;   ///< fraction
  static constexpr int kSpeedScale = 21;  ///< fraction (measured = (1 + k) * true speed)
  static constexpr int kMounting = 22;    ///< 2: vehicle-frame pitch, yaw misalignment [rad]
  static constexpr int kGnssError = 24;   ///< correlated GNSS position error, NED [m]
};

using ErrorVector = Eigen::Matrix<double, kStateCount, 1>;
using CovarianceMatrix = Eigen::Matrix<double, kStateCount, kStateCount>;

/**
 * IMU error model, body FRD: measured = (1 + scale) .* true + bias (+ noise). The filter
 * compensates raw samples with these before the mechanization (closed-loop feedback).
 */
struct ImuErrors {
  Eigen::Vector3d accel_bias_frd_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_frd_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();
};

/** The nominal (whole-value) state the mechanization integrates. Internal frames: NED / FRD. */
struct InsState {
  Time t = 0.0;
  double latitude_rad = 0.0;
  double longitude_rad = 0.0;
  double height_m = 0.0;  ///< above the WGS84 ellipsoid
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_ned_from_frd = Eigen::Quaterniond::Identity();
  ImuErrors imu_errors;
  double vehicle_speed_scale = 0.0;
  /**
   * Estimated correction of the configured boresight: C_vehicle_from_imu = C(q) C_configured.
   * Errors (pitch, yaw about the vehicle y and z axes) are injected as q <- Exp([0 dp dy]) q.
   */
  Eigen::Quaterniond q_mounting_correction = Eigen::Quaterniond::Identity();
  /** The correlated part of the GNSS position error (fix = antenna + this + white noise). */
  Eigen::Vector3d gnss_error_ned_m = Eigen::Vector3d::Zero();
};

/**
 * Error-state convention: true = nominal (+) dx, with dr = NED metres, dv additive,
 * C_true = Exp(dphi) * C_nominal (navigation-frame perturbation) and additive sensor errors.
 */
void injectErrorState(const ErrorVector& error, InsState& state);
/** The error dx with `to` = `from` (+) dx (first order in position, exact in attitude). */
ErrorVector errorStateBetween(const InsState& from, const InsState& to);

/** Quaternion of a rotation vector [rad] and its inverse map. */
Eigen::Quaterniond quaternionFromRotationVector(const Eigen::Vector3d& rotation_vector_rad);
Eigen::Vector3d rotationVectorFromQuaternion(const Eigen::Quaterniond& q);

bool isFinite(const InsState& state);

}  // namespace ins_ndt_fdie::ins
