/** @brief Error-state injection and differences for the nominal INS state. */
#include "ins_state.h"

#include <ins_ndt_fdie/earth_model.h>

#include <cmath>

namespace ins_ndt_fdie::ins {

Eigen::Quaterniond quaternionFromRotationVector(const Eigen::Vector3d& rotation_vector_rad) {
  const double angle = rotation_vector_rad.norm();
  if (angle < 1e-8) {
    // Second-order series: exact to double precision for such small angles.
    const Eigen::Vector3d half = 0.5 * rotation_vector_rad;
    return Eigen::Quaterniond(1.0 - 0.125 * angle * angle, half.x(), half.y(), half.z())
        .normalized();
  }
  const double half_angle = 0.5 * angle;
  const Eigen::Vector3d axis_scaled = rotation_vector_rad * (std::sin(half_angle) / angle);
  return Eigen::Quaterniond(std::cos(half_angle), axis_scaled.x(), axis_scaled.y(),
                            axis_scaled.z());
}

Eigen::Vector3d rotationVectorFromQuaternion(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // shortest rotation
  const double sin_half = q.vec().norm();
  if (sin_half < 1e-12) return 2.0 * q.vec();
  const double angle = 2.0 * std::atan2(sin_half, q.w());
  return q.vec() * (angle / sin_half);
}

void injectErrorState(const ErrorVector& error, InsState& state) {
  const EarthRadii radii = earthRadii(state.latitude_rad);
  const Eigen::Vector3d dr = error.segment<3>(StateIndex::kPosition);
  state.latitude_rad += dr.x() / (radii.meridian_m + state.height_m);
  state.longitude_rad +=
      dr.y() / ((radii.prime_vertical_m + state.height_m) * std::cos(state.latitude_rad));
  state.height_m -= dr.z();
  state.velocity_ned_mps += error.segment<3>(StateIndex::kVelocity);
  state.q_ned_from_frd =
      (quaternionFromRotationVector(error.segment<3>(StateIndex::kAttitude)) * state.q_ned_from_frd)
          .normalized();
  ImuErrors& e = state.imu_errors;
  e.accel_bias_frd_mps2 += error.segment<3>(StateIndex::kAccelBias);
  e.gyro_bias_frd_radps += error.segment<3>(StateIndex::kGyroBias);
  e.accel_scale += error.segment<3>(StateIndex::kAccelScale);
  e.gyro_scale += error.segment<3>(StateIndex::kGyroScale);
  state.vehicle_speed_scale += error(StateIndex::kSpeedScale);
  const Eigen::Vector3d mounting(0.0, error(StateIndex::kMounting),
                                 error(StateIndex::kMounting + 1));
  state.q_mounting_correction =
      (quaternionFromRotationVector(mounting) * state.q_mounting_correction).normalized();
  state.gnss_error_ned_m += error.segment<3>(StateIndex::kGnssError);
}

ErrorVector errorStateBetween(const InsState& from, const InsState& to) {
  ErrorVector error;
  const EarthRadii radii = earthRadii(from.latitude_rad);
  const double mean_height_m = 0.5 * (from.height_m + to.height_m);
  error.segment<3>(StateIndex::kPosition)
      << (to.latitude_rad - from.latitude_rad) * (radii.meridian_m + mean_height_m),
      (to.longitude_rad - from.longitude_rad) * (radii.prime_vertical_m + mean_height_m) *
          std::cos(to.latitude_rad),
      -(to.height_m - from.height_m);
  error.segment<3>(StateIndex::kVelocity) = to.velocity_ned_mps - from.velocity_ned_mps;
  error.segment<3>(StateIndex::kAttitude) =
      rotationVectorFromQuaternion(to.q_ned_from_frd * from.q_ned_from_frd.conjugate());
  error.segment<3>(StateIndex::kAccelBias) =
      to.imu_errors.accel_bias_frd_mps2 - from.imu_errors.accel_bias_frd_mps2;
  error.segment<3>(StateIndex::kGyroBias) =
      to.imu_errors.gyro_bias_frd_radps - from.imu_errors.gyro_bias_frd_radps;
  error.segment<3>(StateIndex::kAccelScale) =
      to.imu_errors.accel_scale - from.imu_errors.accel_scale;
  error.segment<3>(StateIndex::kGyroScale) = to.imu_errors.gyro_scale - from.imu_errors.gyro_scale;
  error(StateIndex::kSpeedScale) = to.vehicle_speed_scale - from.vehicle_speed_scale;
  error.segment<2>(StateIndex::kMounting) =
      rotationVectorFromQuaternion(to.q_mounting_correction *
                                   from.q_mounting_correction.conjugate())
          .tail<2>();
  error.segment<3>(StateIndex::kGnssError) = to.gnss_error_ned_m - from.gnss_error_ned_m;
  return error;
}

bool isFinite(const InsState& s) {
  return std::isfinite(s.t) && std::isfinite(s.latitude_rad) && std::isfinite(s.longitude_rad) &&
         std::isfinite(s.height_m) && s.velocity_ned_mps.allFinite() &&
         s.q_ned_from_frd.coeffs().allFinite() && s.imu_errors.accel_bias_frd_mps2.allFinite() &&
         s.imu_errors.gyro_bias_frd_radps.allFinite() && s.imu_errors.accel_scale.allFinite() &&
         s.imu_errors.gyro_scale.allFinite() && std::isfinite(s.vehicle_speed_scale) &&
         s.q_mounting_correction.coeffs().allFinite() && s.gnss_error_ned_m.allFinite() &&
         std::abs(s.latitude_rad) < 0.5 * kPi;
}

}  // namespace ins_ndt_fdie::ins
