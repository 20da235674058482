/** @brief INS/GNSS core: initial alignment from the first fixes, GNSS course and leveling. */
#include "ins_gnss_core.h"

#include <ins_ndt_fdie/earth_model.h>

#include <cmath>

namespace ins_ndt_fdie::ins {

void InsGnssCore::tryAlignment() {
  if (initialized_ || !have_imu_ || !alignment_fix_) return;
  const Time t = last_imu_t_;
  const GnssFix& fix = *alignment_fix_;
  if (std::abs(t - fix.t) > params_.alignment_max_fix_age_s) return;

  // Velocity: the GNSS velocity when it is recent, else the displacement of the last two fixes.
  Eigen::Vector3d velocity_ned;
  Eigen::Matrix3d velocity_covariance_ned;
  Eigen::Matrix3d position_covariance_ned;
  gnssPositionCovariance(fix, position_covariance_ned);
  if (alignment_velocity_ &&
      std::abs(alignment_velocity_->t - fix.t) <= params_.alignment_max_fix_age_s) {
    velocity_ned = nedFromEnu(alignment_velocity_->velocity_enu_mps);
    velocity_covariance_ned = gnssVelocityCovariance(*alignment_velocity_);
  } else if (alignment_previous_fix_ && fix.t > alignment_previous_fix_->t &&
             fix.t - alignment_previous_fix_->t <= 2.0 * params_.alignment_max_fix_age_s) {
    const GnssFix& previous = *alignment_previous_fix_;
    const double dt = fix.t - previous.t;
    velocity_ned =
        nedDifference_m(
            geodeticRadFromDeg(previous.latitude_deg, previous.longitude_deg, previous.height_m),
            geodeticRadFromDeg(fix.latitude_deg, fix.longitude_deg, fix.height_m)) /
        dt;
    velocity_covariance_ned = 2.0 * position_covariance_ned / (dt * dt);
  } else {
    return;
  }
  if (std::hypot(velocity_ned.x(), velocity_ned.y()) < params_.alignment_min_speed_mps) return;

  // Roll/pitch from the last static leveling, else assume level (moving start).
  const bool leveled = static_leveling_.has_value();
  const RollPitch level = leveled ? *static_leveling_ : RollPitch{};
  const double course_rad = std::atan2(velocity_ned.y(), velocity_ned.x());

  InsState s;
  s.t = t;
  s.vehicle_speed_scale = params_.vehicle_speed_scale_initial;
  s.q_ned_from_frd = attitudeFromCourse(level, course_rad, mounting_.c_vehicle_from_imu);
  s.velocity_ned_mps = velocity_ned;
  const GeodeticRad antenna = geodeticRadFromDeg(fix.latitude_deg, fix.longitude_deg, fix.height_m);
  s.latitude_rad = antenna.latitude_rad;
  s.longitude_rad = antenna.longitude_rad;
  s.height_m = antenna.height_m;
  // Move the antenna fix to the IMU at the IMU time.
  ErrorVector shift = ErrorVector::Zero();
  shift.segment<3>(StateIndex::kPosition) =
      velocity_ned * (t - fix.t) - s.q_ned_from_frd * lever_arm_imu_to_gnss_frd_m_;
  injectErrorState(shift, s);

  InitialUncertainty u;
  u.position_covariance_ned_m2 =
      position_covariance_ned + velocity_covariance_ned * std::pow(t - fix.t, 2);
  u.velocity_covariance_ned_m2ps2 = velocity_covariance_ned;
  u.roll_pitch_sigma_rad = params_.initial_roll_pitch_sigma_deg * kDegToRad * (leveled ? 1.0 : 2.0);
  u.heading_sigma_rad = params_.initial_heading_sigma_deg * kDegToRad;
  startFilter(s, initialCovariance(params_, u));
}

}  // namespace ins_ndt_fdie::ins
