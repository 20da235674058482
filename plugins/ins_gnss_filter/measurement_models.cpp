/** @brief Measurement models: innovations and Jacobians w.r.t. the 22-element error state. */
#include "measurement_models.h"

#include <ins_ndt_fdie/earth_model.h>

#include <cmath>

namespace ins_ndt_fdie::ins {
namespace {

constexpr int kR = StateIndex::kPosition;
constexpr int kV = StateIndex::kVelocity;
constexpr int kA = StateIndex::kAttitude;
constexpr int kBg = StateIndex::kGyroBias;
constexpr int kSg = StateIndex::kGyroScale;
constexpr int kMount = StateIndex::kMounting;

GeodeticRad positionOf(const InsState& s) { return {s.latitude_rad, s.longitude_rad, s.height_m}; }

/** Jacobian rows of u = C^T v + w x l (vehicle-independent part) w.r.t. dv, phi, dbg, dsg. */
struct BodyVelocityJacobian {
  Eigen::Vector3d value;
  Eigen::Matrix3d d_velocity, d_attitude, d_gyro_bias, d_gyro_scale;
};

BodyVelocityJacobian bodyVelocityOfPoint(const InsState& s, const Eigen::Vector3d& lever_frd_m,
                                         const ImuRatesFrd& raw_rates) {
  const Eigen::Matrix3d c_bn = s.q_ned_from_frd.toRotationMatrix().transpose();
  const Eigen::Vector3d omega = compensateImu(raw_rates, s.imu_errors).angular_rate_frd_radps;
  BodyVelocityJacobian j;
  j.value = c_bn * s.velocity_ned_mps + omega.cross(lever_frd_m);
  j.d_velocity = c_bn;
  j.d_attitude = c_bn * skew(s.velocity_ned_mps);  // C_true^T = C^T (I - [phi x])
  j.d_gyro_bias = skew(lever_frd_m);               // w_true = w - dbg - diag(w) dsg
  j.d_gyro_scale = skew(lever_frd_m) * omega.asDiagonal();
  return j;
}

}  // namespace

/** J_r^-1 of SO(3): Log(Exp(a) Exp(d)) = a + J_r^-1(a) d + O(d²). */
Eigen::Matrix3d inverseRightJacobianSo3(const Eigen::Vector3d& a) {
  const double angle = a.norm();
  const Eigen::Matrix3d k = skew(a);
  if (angle < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * k + k * k / 12.0;
  const double c =
      1.0 / (angle * angle) - (1.0 + std::cos(angle)) / (2.0 * angle * std::sin(angle));
  return Eigen::Matrix3d::Identity() + 0.5 * k + c * k * k;
}

Eigen::Vector3d nedDifference_m(const GeodeticRad& from, const GeodeticRad& to) {
  const EarthRadii radii = earthRadii(from.latitude_rad);
  return {(to.latitude_rad - from.latitude_rad) * (radii.meridian_m + from.height_m),
          (to.longitude_rad - from.longitude_rad) * (radii.prime_vertical_m + from.height_m) *
              std::cos(from.latitude_rad),
          -(to.height_m - from.height_m)};
}

Eigen::Vector3d correlatedGnssErrorVariance(const Eigen::Matrix3d& covariance_ned, double fraction,
                                            const Eigen::Vector3d& noise_scales) {
  return fraction * covariance_ned.diagonal().cwiseProduct(noise_scales);
}

Measurement gnssPositionMeasurement(const InsState& s, const GeodeticRad& fix,
                                    const Eigen::Matrix3d& covariance_ned_m2,
                                    const Eigen::Vector3d& lever_arm_frd_m) {
  Measurement m(UpdateKind::kGnssPosition, 3);
  const Eigen::Vector3d lever_ned = s.q_ned_from_frd * lever_arm_frd_m;
  m.innovation = nedDifference_m(positionOf(s), fix) - lever_ned - s.gnss_error_ned_m;
  m.jacobian.block<3, 3>(0, kR).setIdentity();
  m.jacobian.block<3, 3>(0, kA) = -skew(lever_ned);
  m.jacobian.block<3, 3>(0, StateIndex::kGnssError).setIdentity();
  m.noise_covariance = covariance_ned_m2;
  return m;
}

Measurement gnssVelocityMeasurement(const InsState& s, const Eigen::Vector3d& velocity_ned_mps,
                                    const Eigen::Matrix3d& covariance_ned_m2ps2,
                                    const Eigen::Vector3d& lever_arm_frd_m,
                                    const ImuRatesFrd& raw_rates) {
  Measurement m(UpdateKind::kGnssVelocity, 3);
  const Eigen::Matrix3d c_nb = s.q_ned_from_frd.toRotationMatrix();
  const Eigen::Vector3d omega = compensateImu(raw_rates, s.imu_errors).angular_rate_frd_radps;
  const EarthRadii radii = earthRadii(s.latitude_rad);
  const Eigen::Vector3d w_in =
      earthRateNed_radps(s.latitude_rad) +
      transportRateNed_radps(s.latitude_rad, s.height_m, s.velocity_ned_mps, radii);
  const Eigen::Vector3d lever_ned = c_nb * lever_arm_frd_m;
  const Eigen::Vector3d rotation_term = c_nb * omega.cross(lever_arm_frd_m);
  const Eigen::Vector3d predicted = s.velocity_ned_mps + rotation_term - w_in.cross(lever_ned);
  m.innovation = velocity_ned_mps - predicted;
  m.jacobian.block<3, 3>(0, kV).setIdentity();
  m.jacobian.block<3, 3>(0, kA) = -skew(rotation_term) + skew(w_in) * skew(lever_ned);
  m.jacobian.block<3, 3>(0, kBg) = c_nb * skew(lever_arm_frd_m);
  m.jacobian.block<3, 3>(0, kSg) = c_nb * skew(lever_arm_frd_m) * omega.asDiagonal();
  m.noise_covariance = covariance_ned_m2ps2;
  return m;
}

Measurement zuptMeasurement(const InsState& s, double sigma_mps) {
  Measurement m(UpdateKind::kZupt, 3);
  m.innovation = -s.velocity_ned_mps;
  m.jacobian.block<3, 3>(0, kV).setIdentity();
  m.noise_covariance = Eigen::Matrix3d::Identity() * sigma_mps * sigma_mps;
  return m;
}

double headingRad(const Eigen::Quaterniond& q_ned_from_frd) {
  const Eigen::Matrix3d c = q_ned_from_frd.toRotationMatrix();
  return std::atan2(c(1, 0), c(0, 0));
}

void StationaryRateMean::reset(Time t) {
  start_t_ = first_t_ = last_t_ = t;
  count_ = 0;
  sum_.setZero();
  sum_vertical_ = sum_vertical_squares_ = 0.0;
}

void StationaryRateMean::add(const ImuRatesFrd& raw, const Eigen::Quaterniond& q_ned_from_frd) {
  if (count_ == 0) first_t_ = raw.t;
  last_t_ = raw.t;
  ++count_;
  sum_ += raw.angular_rate_frd_radps;
  const double vertical = (q_ned_from_frd * raw.angular_rate_frd_radps).z();
  sum_vertical_ += vertical;
  sum_vertical_squares_ += vertical * vertical;
}

Eigen::Vector3d StationaryRateMean::meanRawRateFrd() const {
  return count_ > 0 ? Eigen::Vector3d(sum_ / count_) : Eigen::Vector3d::Zero();
}

double StationaryRateMean::verticalRateVariance() const {
  if (count_ < 2) return 0.0;
  const double mean = sum_vertical_ / count_;
  return std::max(0.0, (sum_vertical_squares_ - count_ * mean * mean) / (count_ - 1));
}

double StationaryRateMean::meanSampleInterval() const {
  return count_ > 1 ? (last_t_ - first_t_) / (count_ - 1) : 0.0;
}

Measurement zihrMeasurement(const InsState& s, const ImuRatesFrd& mean_raw_rates,
                            double rate_variance_rad2ps2) {
  Measurement m(UpdateKind::kZihr, 1);
  const Eigen::Matrix3d c_nb = s.q_ned_from_frd.toRotationMatrix();
  const ImuErrors& e = s.imu_errors;
  const Eigen::Vector3d omega = compensateImu(mean_raw_rates, e).angular_rate_frd_radps;
  const Eigen::Vector3d g = c_nb * omega;
  const Eigen::Vector3d one_plus_scale = Eigen::Vector3d::Ones() + e.gyro_scale;
  const Eigen::RowVector3d down_c = c_nb.row(2);
  m.innovation(0) = earthRateNed_radps(s.latitude_rad).z() - g.z();
  // (I + [phi x]) C w = g - [g x] phi; w(b + db, s + ds) = w - (db + diag(w) ds) ./ (1 + s).
  m.jacobian.block<1, 3>(0, kA) = -skew(g).row(2);
  m.jacobian.block<1, 3>(0, kBg) = -down_c * one_plus_scale.cwiseInverse().asDiagonal();
  m.jacobian.block<1, 3>(0, kSg) = -down_c * omega.cwiseQuotient(one_plus_scale).asDiagonal();
  // Down Earth rate -Omega sin(lat), lat + dN / (M + h).
  const EarthRadii radii = earthRadii(s.latitude_rad);
  m.jacobian(0, kR) =
      kEarthRotationRate_radps * std::cos(s.latitude_rad) / (radii.meridian_m + s.height_m);
  m.noise_covariance(0, 0) = rate_variance_rad2ps2;
  return m;
}

Eigen::Matrix3d vehicleFromImu(const InsState& s, const VehicleMounting& mounting) {
  return s.q_mounting_correction.toRotationMatrix() * mounting.c_vehicle_from_imu;
}

Eigen::Vector3d constraintPointVelocityVehicleFrame(const InsState& s,
                                                    const VehicleMounting& mounting,
                                                    const ImuRatesFrd& raw_rates) {
  return vehicleFromImu(s, mounting) *
         bodyVelocityOfPoint(s, mounting.lever_arm_imu_to_constraint_point_frd_m, raw_rates).value;
}

Measurement nhcMeasurement(const InsState& s, const VehicleMounting& mounting,
                           const ImuRatesFrd& raw_rates, double sigma_lateral_mps,
                           double sigma_vertical_mps) {
  Measurement m(UpdateKind::kNhc, 2);
  const BodyVelocityJacobian j =
      bodyVelocityOfPoint(s, mounting.lever_arm_imu_to_constraint_point_frd_m, raw_rates);
  const Eigen::Matrix3d c_vb = vehicleFromImu(s, mounting);
  const Eigen::Matrix<double, 2, 3> select = c_vb.bottomRows<2>();
  const Eigen::Vector3d u_vehicle = c_vb * j.value;
  m.innovation = -u_vehicle.tail<2>();
  m.jacobian.block<2, 3>(0, kV) = select * j.d_velocity;
  m.jacobian.block<2, 3>(0, kA) = select * j.d_attitude;
  m.jacobian.block<2, 3>(0, kBg) = select * j.d_gyro_bias;
  m.jacobian.block<2, 3>(0, kSg) = select * j.d_gyro_scale;
  // u(e) = Exp([0 e]) u: du/de = -[u x] (pitch, yaw columns), H = du/de.
  m.jacobian.block<2, 2>(0, kMount) = -skew(u_vehicle).block<2, 2>(1, 1);
  m.noise_covariance(0, 0) = sigma_lateral_mps * sigma_lateral_mps;
  m.noise_covariance(1, 1) = sigma_vertical_mps * sigma_vertical_mps;
  return m;
}

Measurement vehicleSpeedMeasurement(const InsState& s, const VehicleMounting& mounting,
                                    const ImuRatesFrd& raw_rates, double speed_mps,
                                    double variance_m2ps2) {
  Measurement m(UpdateKind::kVehicleSpeed, 1);
  const BodyVelocityJacobian j =
      bodyVelocityOfPoint(s, mounting.lever_arm_imu_to_constraint_point_frd_m, raw_rates);
  const Eigen::Matrix3d c_vb = vehicleFromImu(s, mounting);
  const Eigen::RowVector3d forward = c_vb.row(0);
  const double scale = 1.0 + s.vehicle_speed_scale;
  const double forward_speed = forward * j.value;
  const Eigen::Vector3d u_vehicle = c_vb * j.value;
  m.innovation(0) = speed_mps - scale * forward_speed;
  m.jacobian.block<1, 3>(0, kV) = scale * forward * j.d_velocity;
  m.jacobian.block<1, 3>(0, kA) = scale * forward * j.d_attitude;
  m.jacobian.block<1, 3>(0, kBg) = scale * forward * j.d_gyro_bias;
  m.jacobian.block<1, 3>(0, kSg) = scale * forward * j.d_gyro_scale;
  m.jacobian(0, StateIndex::kSpeedScale) = forward_speed;
  m.jacobian.block<1, 2>(0, kMount) = -scale * skew(u_vehicle).block<1, 2>(0, 1);
  m.noise_covariance(0, 0) = variance_m2ps2;
  return m;
}

Measurement poseMeasurement(const InsState& s, const GeodeticRad& position,
                            const Eigen::Quaterniond& q_ned_from_frd,
                            const Eigen::Matrix<double, 6, 6>& covariance_ned) {
  Measurement m(UpdateKind::kPose, 6);
  m.innovation.head<3>() = nedDifference_m(positionOf(s), position);
  m.innovation.tail<3>() =
      rotationVectorFromQuaternion(q_ned_from_frd * s.q_ned_from_frd.conjugate());
  m.jacobian.block<3, 3>(0, kR).setIdentity();
  // nu = Log(C_meas C^T Exp(-phi)): exact for large LiDAR innovations too.
  m.jacobian.block<3, 3>(3, kA) = inverseRightJacobianSo3(m.innovation.tail<3>());
  m.noise_covariance = covariance_ned;
  return m;
}

}  // namespace ins_ndt_fdie::ins
