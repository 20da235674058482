/** @brief Initial alignment helpers and the initial error covariance. */
#include "initial_alignment.h"

#include <cmath>

namespace ins_ndt_fdie::ins {

RollPitch levelingFromSpecificForce(const Eigen::Vector3d& f) {
  RollPitch level;
  level.roll_rad = std::atan2(-f.y(), -f.z());
  level.pitch_rad = std::atan2(f.x(), std::sqrt(f.y() * f.y() + f.z() * f.z()));
  return level;
}

Eigen::Quaterniond quaternionFromEulerNed(double roll_rad, double pitch_rad, double heading_rad) {
  return (Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
      .normalized();
}

Eigen::Quaterniond attitudeFromCourse(const RollPitch& level, double course_rad,
                                      const Eigen::Matrix3d& c_vehicle_from_imu) {
  const Eigen::Quaterniond leveled = quaternionFromEulerNed(level.roll_rad, level.pitch_rad, 0.0);
  // Vehicle forward axis in IMU axes, then in the leveled (heading zero) frame.
  const Eigen::Vector3d forward_leveled =
      leveled * (c_vehicle_from_imu.transpose() * Eigen::Vector3d::UnitX());
  const double forward_heading = std::atan2(forward_leveled.y(), forward_leveled.x());
  return quaternionFromEulerNed(level.roll_rad, level.pitch_rad, course_rad - forward_heading);
}

CovarianceMatrix initialCovariance(const InsGnssParams& params, const InitialUncertainty& u) {
  const ImuErrorSigmasSi si = toSi(effectiveImuGrade(params));
  CovarianceMatrix p = CovarianceMatrix::Zero();
  p.block<3, 3>(StateIndex::kPosition, StateIndex::kPosition) = u.position_covariance_ned_m2;
  p.block<3, 3>(StateIndex::kVelocity, StateIndex::kVelocity) = u.velocity_covariance_ned_m2ps2;
  p.diagonal().segment<2>(StateIndex::kAttitude).setConstant(std::pow(u.roll_pitch_sigma_rad, 2));
  p(StateIndex::kAttitude + 2, StateIndex::kAttitude + 2) = std::pow(u.heading_sigma_rad, 2);
  // Unknown turn-on bias plus the in-run process at its steady state.
  const auto set_block = [&p](int first, double variance) {
    p.diagonal().segment<3>(first).setConstant(variance);
  };
  set_block(StateIndex::kAccelBias,
            std::pow(si.accel_turn_on_bias_mps2, 2) + std::pow(si.accel_bias_instability_mps2, 2));
  set_block(StateIndex::kGyroBias,
            std::pow(si.gyro_turn_on_bias_radps, 2) + std::pow(si.gyro_bias_instability_radps, 2));
  set_block(StateIndex::kAccelScale, std::pow(si.accel_scale_factor, 2));
  set_block(StateIndex::kGyroScale, std::pow(si.gyro_scale_factor, 2));
  const bool estimate_speed_scale = params.vehicle_speed_scale_mode == "estimate";
  p(StateIndex::kSpeedScale, StateIndex::kSpeedScale) =
      estimate_speed_scale ? std::pow(params.vehicle_speed_scale_sigma, 2) : 0.0;
  p.diagonal()
      .segment<2>(StateIndex::kMounting)
      .setConstant(std::pow(params.imu_mounting_sigma_deg * kDegreesToRadians, 2));
  // The correlated GNSS error at its steady state for the position's initial uncertainty.
  p.diagonal().segment<3>(StateIndex::kGnssError) =
      params.gnss_correlated_error_fraction * u.position_covariance_ned_m2.diagonal();
  return p;
}

ImuGrade effectiveImuGrade(const InsGnssParams& params) {
  ImuGrade grade = params.custom;
  if (!imuGradeByName(params.imu_grade, grade)) grade = params.custom;
  return grade;
}

ProcessNoise processNoiseFromParams(const InsGnssParams& params) {
  const ImuErrorSigmasSi si = toSi(effectiveImuGrade(params));
  ProcessNoise n;
  n.accel_noise_density_mps2_per_sqrt_hz = si.accel_noise_density_mps2_per_sqrt_hz;
  n.gyro_noise_density_radps_per_sqrt_hz = si.gyro_noise_density_radps_per_sqrt_hz;
  n.accel_bias_sigma_mps2 = si.accel_bias_instability_mps2;
  n.accel_bias_time_constant_s = si.accel_bias_correlation_time_s;
  n.gyro_bias_sigma_radps = si.gyro_bias_instability_radps;
  n.gyro_bias_time_constant_s = si.gyro_bias_correlation_time_s;
  n.accel_scale_sigma = si.accel_scale_factor;
  n.gyro_scale_sigma = si.gyro_scale_factor;
  n.scale_time_constant_s = si.scale_factor_correlation_time_s;
  const bool estimate_speed_scale = params.vehicle_speed_scale_mode == "estimate";
  n.speed_scale_random_walk_per_sqrt_s =
      estimate_speed_scale ? params.vehicle_speed_scale_random_walk_per_sqrt_s : 0.0;
  n.gnss_error_time_constant_s = params.gnss_correlated_error_fraction > 0.0
                                     ? params.gnss_correlated_error_time_constant_s
                                     : 0.0;
  n.process = params.sensor_error_process == "random_walk" ? SensorErrorProcess::kRandomWalk
                                                           : SensorErrorProcess::kGaussMarkov;
  return n;
}

}  // namespace ins_ndt_fdie::ins
