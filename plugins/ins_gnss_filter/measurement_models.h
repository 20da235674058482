/** @brief Measurement models (nu, H, R): GNSS, ZUPT, ZIHR, NHC, vehicle speed, pose. */
#pragma once

#include "error_state_ekf.h"
#include "strapdown.h"

namespace ins_ndt_fdie::ins {

/** Geodetic position in radians (internal form). */
struct GeodeticRad {
  double latitude_rad = 0.0;
  double longitude_rad = 0.0;
  double height_m = 0.0;
};

/** How the IMU sits in the vehicle (body FRD axes, internal form). */
struct VehicleMounting {
  Eigen::Matrix3d c_vehicle_from_imu = Eigen::Matrix3d::Identity();  ///< boresight
  Eigen::Vector3d lever_arm_imu_to_constraint_point_frd_m = Eigen::Vector3d::Zero();
};

/** The correlated GNSS error's steady-state variance per NED axis [m²]: `fraction` of a fix's
 *  variance (diagonal of covariance_ned) times the receiver noise scale learnt per axis. */
Eigen::Vector3d correlatedGnssErrorVariance(const Eigen::Matrix3d& covariance_ned, double fraction,
                                            const Eigen::Vector3d& noise_scales);

/** Antenna position fix: nu = fix - (r_imu + C l) in NED metres; H_r = I, H_phi = -[C l x]. */
Measurement gnssPositionMeasurement(const InsState& state, const GeodeticRad& fix,
                                    const Eigen::Matrix3d& covariance_ned_m2,
                                    const Eigen::Vector3d& lever_arm_imu_to_gnss_frd_m);

/**
 * Antenna velocity: v + C (w_ib x l) - w_in x (C l), with w_ib the compensated gyro rate of
 * `raw_rates` (so the gyro bias and scale columns of H are populated).
 */
Measurement gnssVelocityMeasurement(const InsState& state, const Eigen::Vector3d& velocity_ned_mps,
                                    const Eigen::Matrix3d& covariance_ned_m2ps2,
                                    const Eigen::Vector3d& lever_arm_imu_to_gnss_frd_m,
                                    const ImuRatesFrd& raw_rates);

/** Zero velocity: nu = -v^n. */
Measurement zuptMeasurement(const InsState& state, double sigma_mps);

/** Heading of the body FRD x axis from north [rad]. */
double headingRad(const Eigen::Quaterniond& q_ned_from_frd);

/** The raw gyro samples of one ZIHR interval while the vehicle stands: their mean (FRD) and
 *  the sample variance of their vertical (NED down) component. */
class StationaryRateMean {
 public:
  void reset(Time t);
  /** One raw sample; `q_ned_from_frd` projects it on the local vertical for the variance. */
  void add(const ImuRatesFrd& raw, const Eigen::Quaterniond& q_ned_from_frd);
  Time startTime() const { return start_t_; }
  int count() const { return count_; }
  Eigen::Vector3d meanRawRateFrd() const;
  /** [(rad/s)²] sample variance of the vertical rate (0 with fewer than two samples). */
  double verticalRateVariance() const;
  /** [s] mean spacing of the samples (span / (count - 1)); 0 with fewer than two. */
  double meanSampleInterval() const;

 private:
  Time start_t_ = 0.0, first_t_ = 0.0, last_t_ = 0.0;
  int count_ = 0;
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();
  double sum_vertical_ = 0.0, sum_vertical_squares_ = 0.0;
};

/**
 * Zero heading rate (ZIHR) while stationary: the true body rate is the Earth's rotation, so the
 * interval's mean raw gyro rate, compensated and rotated into NED, has the Earth rate as its
 * down component; what is left is explained by the gyro bias and scale errors (and, through
 * [g x], a tilt). nu = e_D^T (w_ie^n - C_nb w_mean), H = e_D^T [-[g x], -C diag(1/(1+s)),
 * -C diag(w/(1+s))] in the attitude, gyro bias and scale columns (plus the Earth rate's
 * latitude term), g = C_nb w_mean.
 * `rate_variance`: of the mean's vertical component [(rad/s)²]. The heading itself is not
 * measured (it is not observable at rest): the update stops its drift by observing the bias,
 * and corrects the drift already accrued through the heading-bias correlation of P.
 */
Measurement zihrMeasurement(const InsState& state, const ImuRatesFrd& mean_raw_rates,
                            double rate_variance_rad2ps2);

/** The boresight vehicle <- IMU: the configured mounting with the state's estimated correction. */
Eigen::Matrix3d vehicleFromImu(const InsState& state, const VehicleMounting& mounting);

/** Vehicle-frame velocity of the constraint point (rear axle): C_vb (C^T v + w x l). */
Eigen::Vector3d constraintPointVelocityVehicleFrame(const InsState& state,
                                                    const VehicleMounting& mounting,
                                                    const ImuRatesFrd& raw_rates);

/**
 * Non-holonomic constraint: lateral and vertical vehicle velocity are zero (2 rows). The
 * mounting columns make the boresight pitch and yaw observable whenever the vehicle moves
 * (d u_vehicle / d e = -[u_vehicle x]: a yaw error shows as lateral, a pitch error as vertical
 * velocity proportional to the speed).
 */
Measurement nhcMeasurement(const InsState& state, const VehicleMounting& mounting,
                           const ImuRatesFrd& raw_rates, double sigma_lateral_mps,
                           double sigma_vertical_mps);

/** Vehicle speed: measured = (1 + k) * forward vehicle velocity of the constraint point. */
Measurement vehicleSpeedMeasurement(const InsState& state, const VehicleMounting& mounting,
                                    const ImuRatesFrd& raw_rates, double speed_mps,
                                    double variance_m2ps2);

/**
 * Pose of the body (IMU) frame: nu = [position NED m; Log(C_meas C^T)]; H = [I, J_r^-1(nu_rot)]
 * in the position and attitude columns. Covariance: NED position and NED small-angle rotation.
 */
Measurement poseMeasurement(const InsState& state, const GeodeticRad& position,
                            const Eigen::Quaterniond& q_ned_from_frd,
                            const Eigen::Matrix<double, 6, 6>& covariance_ned);

/** J_r^-1 of SO(3): Log(Exp(a) Exp(d)) = a + J_r^-1(a) d + O(d²). */
Eigen::Matrix3d inverseRightJacobianSo3(const Eigen::Vector3d& a);

/** NED metres from `from` to `to` (local radii at `from`). */
Eigen::Vector3d nedDifference_m(const GeodeticRad& from, const GeodeticRad& to);

}  // namespace ins_ndt_fdie::ins
