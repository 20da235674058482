/** @brief INS/GNSS core: measurement intake, initial alignment, updates and constraints. */
#include "ins_gnss_core.h"

#include <ins_ndt_fdie/earth_model.h>

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie::ins {
namespace {

/** Raises every variance to at least min_sigma². */
Eigen::Matrix3d withVarianceFloor(Eigen::Matrix3d covariance, double min_sigma) {
  for (int i = 0; i < 3; ++i) covariance(i, i) = std::max(covariance(i, i), min_sigma * min_sigma);
  return covariance;
}

bool usableCovariance(bool known, const Eigen::Matrix3d& covariance) {
  return known && covariance.allFinite() && (covariance.diagonal().array() > 0.0).all();
}

/** The rows [first, first + count) of a measurement, as a measurement of `kind`. */
Measurement rowsOf(const Measurement& m, int first, int count, UpdateKind kind) {
  Measurement out(kind, count);
  out.innovation = m.innovation.segment(first, count);
  out.jacobian = m.jacobian.middleRows(first, count);
  out.noise_covariance = m.noise_covariance.block(first, first, count, count);
  return out;
}

}  // namespace

size_t InsGnssCore::gnssStatusClass(GnssFixStatus status) {
  return static_cast<size_t>(
      std::clamp(static_cast<int>(status), 0, static_cast<int>(kFixStatusClasses) - 1));
}

void InsGnssCore::processGnssFix(const GnssFix& fix) {
  ++counters_.fixes_received;
  if (!fix.isValid()) {
    ++counters_.fixes_without_status_ignored;
    return;
  }
  if (!std::isfinite(fix.t) || !std::isfinite(fix.latitude_deg) ||
      !std::isfinite(fix.longitude_deg) || !std::isfinite(fix.height_m) ||
      std::abs(fix.latitude_deg) >= 90.0) {
    ++counters_.fixes_nonfinite_skipped;
    return;
  }
  if (!map_frame_) setDatum({fix.latitude_deg, fix.longitude_deg, fix.height_m});
  if (!initialized_) {
    alignment_previous_fix_ = alignment_fix_;
    alignment_fix_ = fix;
    tryAlignment();
    return;
  }
  Pending p;
  p.type = Pending::Type::kGnssFix;
  p.t = fix.t;
  p.fix = fix;
  queue(p);
}

void InsGnssCore::processGnssVelocity(const GnssVelocity& velocity) {
  if (!std::isfinite(velocity.t) || !velocity.velocity_enu_mps.allFinite()) {
    ++counters_.velocities_nonfinite_skipped;
    return;
  }
  stationarity_.addGnssSpeed(velocity.t, velocity.velocity_enu_mps.head<2>().norm());
  if (!initialized_) {
    alignment_velocity_ = velocity;
    tryAlignment();
    return;
  }
  if (!params_.use_gnss_velocity) return;
  Pending p;
  p.type = Pending::Type::kGnssVelocity;
  p.t = velocity.t;
  p.velocity = velocity;
  queue(p);
}

void InsGnssCore::processWheelSpeed(const WheelSpeed& speed) {
  if (!std::isfinite(speed.t) || !std::isfinite(speed.speed_mps)) {
    ++counters_.speeds_nonfinite_skipped;
    return;
  }
  stationarity_.addVehicleSpeed(speed.t, speed.speed_mps);
  if (!params_.use_vehicle_speed) return;
  if (!initialized_) {
    ++counters_.measurements_before_initialization;
    return;
  }
  if (speed.t - last_speed_update_t_ < params_.vehicle_speed_update_interval_s) return;
  last_speed_update_t_ = speed.t;
  Pending p;
  p.type = Pending::Type::kVehicleSpeed;
  p.t = speed.t;
  p.speed = speed;
  queue(p);
}

void InsGnssCore::fusePose(Time t, const Eigen::Vector3d& position_enu_m,
                           const Eigen::Quaterniond& q_enu_from_flu,
                           const Eigen::Matrix<double, 6, 6>& covariance_map) {
  if (!std::isfinite(t) || !position_enu_m.allFinite() || !q_enu_from_flu.coeffs().allFinite() ||
      q_enu_from_flu.norm() < 1e-6 || !covariance_map.allFinite()) {
    ++counters_.poses_invalid_skipped;
    return;
  }
  if (!initialized_ || !map_frame_) {
    ++counters_.measurements_before_initialization;
    return;
  }
  Pending p;
  p.type = Pending::Type::kPose;
  p.t = t;
  p.pose_position_enu_m = position_enu_m;
  p.pose_q_enu_from_flu = q_enu_from_flu.normalized();
  p.pose_covariance_map = covariance_map;
  queue(p);
}

void InsGnssCore::requestPoseClone(Time t) {
  if (!std::isfinite(t)) return;
  if (!initialized_) {
    ++counters_.measurements_before_initialization;
    return;
  }
  if (t < state_.t) {
    ++counters_.pose_clones_late_skipped;
    return;
  }
  Pending p;
  p.type = Pending::Type::kPoseClone;
  p.t = t;
  if (t == state_.t) {
    applyMeasurement(p);
    return;
  }
  auto it = pending_.end();
  while (it != pending_.begin() && (it - 1)->t > p.t) --it;
  pending_.insert(it, std::move(p));
}

void InsGnssCore::addPoseClone() {
  PoseClones& clones = ekf_.clones();
  clones.add(state_, ekf_.covariance());
  ++counters_.pose_clones;
  while (static_cast<int>(clones.size()) > params_.max_pose_clones) {
    clones.remove(0);
    ++counters_.pose_clones_dropped;
  }
}

std::optional<UpdateDecision> InsGnssCore::fuseLidarMotion(Time t_from, Time t_to,
                                                           const RelativePose& measured) {
  constexpr double kSameStamp_s = 1e-6;
  PoseClones& clones = ekf_.clones();
  const int from = clones.indexOf(t_from, kSameStamp_s);
  const int to = clones.indexOf(t_to, kSameStamp_s);
  if (!initialized_ || from < 0 || to < 0 || from == to) {
    ++counters_.lidar_motions_without_clone;
    return std::nullopt;
  }
  flushCovariance();  // P_xx and P_cx at the filter's time
  if (!initialized_) return std::nullopt;
  const CloneMeasurement m = relativePoseMeasurement(clones, from, to, measured);
  const bool adaptive = params_.lidar_motion_noise_scale_adaptive;
  const double scale = adaptive ? lidar_motion_noise_scale_.scale() : 1.0;  // epochs before
  // The relative motion's prior covariance (the clones' before this update), for the scale.
  const Eigen::MatrixXd predicted =
      adaptive ? Eigen::MatrixXd(m.jacobian * clones.own() * m.jacobian.transpose())
               : Eigen::MatrixXd();
  const UpdateDecision decision =
      fuseWith(params_.fault_isolation_enabled && params_.gate_lidar_motion, [&](bool gated) {
        UpdateDecision d = ekf_.updateClones(UpdateKind::kLidarMotion, m.innovation, m.jacobian,
                                             scale * m.noise, t_to, gated, state_);
        d.noise_scale = scale;
        return d;
      });
  ++(decision.accepted ? counters_.lidar_motions_fused : counters_.lidar_motions_rejected);
  if (adaptive) learnLidarMotionNoiseScale(m, predicted, decision);
  while (!clones.empty() && clones.clones().front().t < t_to - kSameStamp_s) clones.remove(0);
  return decision;
}

void InsGnssCore::learnLidarMotionNoiseScale(const CloneMeasurement& m,
                                             const Eigen::MatrixXd& predicted,
                                             const UpdateDecision& decision) {
  // As for GNSS: a re-admission's innovation is the prediction's drift, and a standing
  // vehicle's zero motions say nothing about the matcher's error while moving.
  if (decision.reason == DecisionReason::kReadmittedAfterLockout || was_stationary_) return;
  if (params_.lidar_motion_noise_scale.learn_from == "all") {
    lidar_motion_noise_scale_.add(m.innovation, predicted, m.noise);
  } else if (decision.reason == DecisionReason::kAccepted) {
    lidar_motion_noise_scale_.add(m.innovation, predicted, m.noise, params_.gate.probability);
  } else if (decision.reason == DecisionReason::kAcceptedUngated) {
    lidar_motion_noise_scale_.add(m.innovation, predicted, m.noise);
  }
}

void InsGnssCore::queue(Pending pending) {
  if (pending.t < state_.t - params_.max_measurement_latency_s) {
    ++counters_.measurements_too_old_dropped;
    return;
  }
  if (pending.t <= state_.t) {  // late but recent: the innovation uses the state at its time
    applyMeasurement(pending);
    return;
  }
  auto it = pending_.end();
  while (it != pending_.begin() && (it - 1)->t > pending.t) --it;
  pending_.insert(it, std::move(pending));
}

void InsGnssCore::applyDueMeasurements(Time up_to) {
  while (initialized_ && !pending_.empty() && pending_.front().t <= up_to) {
    const Pending p = pending_.front();
    pending_.pop_front();
    integrateTo(p.t);
    if (initialized_) applyMeasurement(p);
  }
}

bool InsGnssCore::gnssPositionCovariance(const GnssFix& fix, Eigen::Matrix3d& cov_ned) const {
  const bool known = usableCovariance(fix.covariance_known, fix.covariance_enu_m2);
  if (known) {
    cov_ned = nedFromEnuCovariance(fix.covariance_enu_m2) * params_.gnss_covariance_scale;
  } else {
    const double h = params_.gnss_default_horizontal_sigma_m;
    const double v = params_.gnss_default_vertical_sigma_m;
    cov_ned = Eigen::Vector3d(h * h, h * h, v * v).asDiagonal();
  }
  cov_ned = withVarianceFloor(cov_ned, params_.gnss_min_sigma_m);
  return known;
}

Eigen::Matrix3d InsGnssCore::splitCorrelatedGnssError(const Eigen::Matrix3d& cov_ned,
                                                      GnssFixStatus status) {
  const double fraction = params_.gnss_correlated_error_fraction;
  if (!(fraction > 0.0)) return cov_ned;
  const Eigen::Vector3d scales = params_.gnss_correlated_error_noise_scaled
                                     ? gnssPositionNoiseScales(status)
                                     : Eigen::Vector3d::Ones();
  ekf_.setGnssErrorVariance(correlatedGnssErrorVariance(cov_ned, fraction, scales));
  return (1.0 - fraction) * cov_ned;
}

Eigen::Vector3d InsGnssCore::gnssPositionNoiseScales(GnssFixStatus status) const {
  if (!params_.gnss_noise_scale_adaptive) return Eigen::Vector3d::Ones();
  const PositionNoiseScales& scales = gnss_position_noise_scales_[gnssStatusClass(status)];
  if (params_.gnss_position_test == "joint") return Eigen::Vector3d::Constant(scales.joint.scale());
  return {scales.horizontal.scale(), scales.horizontal.scale(), scales.vertical.scale()};
}

Eigen::Matrix3d InsGnssCore::gnssVelocityCovariance(const GnssVelocity& velocity) const {
  Eigen::Matrix3d cov_ned;
  if (usableCovariance(velocity.covariance_known, velocity.covariance_enu_m2ps2)) {
    cov_ned = nedFromEnuCovariance(velocity.covariance_enu_m2ps2);
  } else {
    const double h2 = std::pow(params_.gnss_velocity_default_sigma_mps, 2);
    cov_ned = Eigen::Vector3d(h2, h2, std::pow(params_.gnss_velocity_default_vertical_sigma_mps, 2))
                  .asDiagonal();
  }
  return withVarianceFloor(cov_ned, params_.gnss_velocity_min_sigma_mps);
}

void InsGnssCore::applyMeasurement(const Pending& p) {
  flushCovariance();
  if (!initialized_) return;
  // Late measurements: innovation and Jacobian from the nominal state at their time stamp.
  InsState at = state_;
  if (p.t < state_.t) {
    if (const std::optional<InsState> past = insStateAt(p.t)) at = *past;
  }
  switch (p.type) {
    case Pending::Type::kGnssFix: {
      Eigen::Matrix3d cov_ned;
      if (!gnssPositionCovariance(p.fix, cov_ned)) ++counters_.fixes_default_covariance;
      cov_ned = splitCorrelatedGnssError(cov_ned, p.fix.status);
      const GeodeticRad fix =
          geodeticRadFromDeg(p.fix.latitude_deg, p.fix.longitude_deg, p.fix.height_m);
      fuseGnssPosition(gnssPositionMeasurement(at, fix, cov_ned, lever_arm_imu_to_gnss_frd_m_), p.t,
                       p.fix.status);
      break;
    }
    case Pending::Type::kGnssVelocity: {
      const Eigen::Vector3d velocity_ned =
          gnssVelocityAtStamp(p.t, nedFromEnu(p.velocity.velocity_enu_mps));
      const Measurement m =
          gnssVelocityMeasurement(at, velocity_ned, gnssVelocityCovariance(p.velocity),
                                  lever_arm_imu_to_gnss_frd_m_, current_raw_);
      const bool vertical_measured =
          params_.gnss_velocity_vertical == "fuse" ||
          (params_.gnss_velocity_vertical == "auto" && p.velocity.velocity_enu_mps.z() != 0.0);
      if (!vertical_measured) ++counters_.gnss_velocities_horizontal_only;
      fuseWithNoiseScale(vertical_measured ? m : rowsOf(m, 0, 2, UpdateKind::kGnssVelocity), p.t,
                         params_.gate_gnss_velocity, gnss_velocity_noise_scale_);
      break;
    }
    case Pending::Type::kVehicleSpeed: {
      const double variance = p.speed.variance_m2ps2 > 0.0
                                  ? p.speed.variance_m2ps2
                                  : std::pow(params_.vehicle_speed_sigma_mps, 2);
      // A speed stamped t that is `latency` late describes t - latency (vehicleSpeedAtStamp).
      const double speed_at_stamp = vehicleSpeedAtStamp(p.t, p.speed.speed_mps, at);
      fuse(vehicleSpeedMeasurement(at, mounting_, current_raw_, speed_at_stamp, variance), p.t,
           params_.gate_vehicle_speed);
      break;
    }
    case Pending::Type::kPoseClone:
      addPoseClone();
      break;
    case Pending::Type::kPose:
      fuse(map_frame_->poseMeasurementFromMap(at, p.pose_position_enu_m, p.pose_q_enu_from_flu,
                                              p.pose_covariance_map),
           p.t, params_.gate_pose);
      break;
  }
}

void InsGnssCore::fuseGnssPosition(const Measurement& m, Time t, GnssFixStatus status) {
  PositionNoiseScales& scales = gnss_position_noise_scales_[gnssStatusClass(status)];
  if (params_.gnss_position_test == "joint") {
    fuseWithNoiseScale(m, t, params_.gate_gnss_position, scales.joint);
    return;
  }
  // Sequential updates equal the joint one for a block-diagonal R (NavSatFix covariances are
  // diagonal; a horizontal-vertical cross term is dropped). The vertical innovation is moved
  // by what the horizontal update corrected, to first order.
  const InsState before = state_;
  fuseWithNoiseScale(rowsOf(m, 0, 2, UpdateKind::kGnssHorizontal), t, params_.gate_gnss_position,
                     scales.horizontal);
  if (!initialized_) return;
  Measurement vertical = rowsOf(m, 2, 1, UpdateKind::kGnssVertical);
  vertical.innovation -= vertical.jacobian * errorStateBetween(before, state_);
  fuseWithNoiseScale(vertical, t, params_.gate_gnss_position, scales.vertical);
}

void InsGnssCore::fuseWithNoiseScale(Measurement m, Time t, bool gate_this_kind,
                                     NoiseScaleEstimator& estimator) {
  if (!params_.gnss_noise_scale_adaptive) {
    fuse(m, t, gate_this_kind);
    return;
  }
  const Eigen::Matrix<double, Eigen::Dynamic, kStateCount, 0, kMaxMeasurementDim, kStateCount> hp =
      m.jacobian.lazyProduct(ekf_.covariance());
  const Measurement::Noise predicted_hpht = hp.lazyProduct(m.jacobian.transpose());
  const Measurement::Noise reported_r = m.noise_covariance;
  const double scale = noiseScaleFor(estimator, m, predicted_hpht);
  m.noise_covariance *= scale;
  const UpdateDecision decision = fuse(m, t, gate_this_kind, scale);
  // A re-admission after a lock-out means the guard found the prediction drifted: that
  // innovation is INS error, not receiver noise, and must not inflate the receiver's R. While
  // the vehicle stands, the antenna's multipath error is frozen and the filter sits on it:
  // the innovations are ~0 whatever the receiver's real error, so they would deflate R.
  if (decision.reason == DecisionReason::kReadmittedAfterLockout || was_stationary_) return;
  if (params_.gnss_noise_scale.learn_from == "all") {
    estimator.add(m.innovation, predicted_hpht, reported_r);
  } else if (decision.reason == DecisionReason::kAccepted) {
    estimator.add(m.innovation, predicted_hpht, reported_r, params_.gate.probability);
  } else if (decision.reason == DecisionReason::kAcceptedUngated) {
    estimator.add(m.innovation, predicted_hpht, reported_r);
  }
}

UpdateDecision InsGnssCore::fuse(const Measurement& m, Time t, bool gate_this_kind,
                                 double noise_scale) {
  return fuseWith(params_.fault_isolation_enabled && gate_this_kind, [&](bool gated) {
    UpdateDecision decision = ekf_.update(m, t, gated, state_);
    decision.noise_scale = noise_scale;
    return decision;
  });
}

UpdateDecision InsGnssCore::fuseWith(bool gated,
                                     const std::function<UpdateDecision(bool gated)>& update) {
  std::optional<InsState> before;
  std::optional<CovarianceMatrix> covariance_before;
  if (params_.store_forward_pass) {
    before = state_;
    covariance_before = ekf_.covariance();
  }
  const UpdateDecision decision = update(gated);
  recordDecision(decision);
  if (!decision.accepted) {
    ++counters_.updates_rejected;
    return decision;
  }
  ++counters_.updates_accepted;
  if (decision.reason == DecisionReason::kReadmittedAfterLockout) ++counters_.lockout_readmissions;
  if (params_.store_forward_pass) {
    forward_pass_.beforeUpdate(*before, *covariance_before);
    forward_pass_.afterUpdate(state_, ekf_.covariance());
  }
  // Full Cholesky check at the next covariance propagation; here only the cheap one.
  if (!isFinite(state_)) {
    handleDivergence("nonfinite_state");
  } else if (!ekf_.covarianceLooksSane()) {
    handleDivergence("covariance_not_positive_definite");
  }
  return decision;
}

void InsGnssCore::zihrUpdate() {
  zihr_rates_.add(current_raw_, state_.q_ned_from_frd);
  const Time t = state_.t;
  if (t - zihr_rates_.startTime() < params_.zihr_update_interval_s || zihr_rates_.count() < 2)
    return;
  // Variance of the interval's mean: white noise N² / T from the grade, or the samples' own
  // scatter s² / n when the standing vehicle vibrates more than that. The samples also drive
  // the heading error through the process noise; neglecting that correlation only leaves the
  // heading variance the (tiny) angle random walk growth of the stop: conservative.
  const double span_s = zihr_rates_.meanSampleInterval() * zihr_rates_.count();
  const double density = noise_.gyro_noise_density_radps_per_sqrt_hz;
  const double variance = std::max(density * density / span_s,
                                   zihr_rates_.verticalRateVariance() / zihr_rates_.count());
  ImuRatesFrd mean;
  mean.t = t;
  mean.angular_rate_frd_radps = zihr_rates_.meanRawRateFrd();
  zihr_rates_.reset(t);
  flushCovariance();
  if (!initialized_) return;
  fuse(zihrMeasurement(state_, mean, std::max(variance, 1e-30)), t, params_.gate_constraints);
}

double InsGnssCore::forwardAcceleration_mps2(const InsState& s) const {
  ImuRatesFrd mean;
  mean.specific_force_frd_mps2 = stationarity_.meanSpecificForceFrd();
  const Eigen::Vector3d gravity_frd =
      s.q_ned_from_frd.conjugate() *
      Eigen::Vector3d(0.0, 0.0, normalGravity_mps2(s.latitude_rad, s.height_m));
  const Eigen::Vector3d accel_frd =
      compensateImu(mean, s.imu_errors).specific_force_frd_mps2 + gravity_frd;
  return vehicleFromImu(s, mounting_).row(0).dot(accel_frd);
}

bool InsGnssCore::accelerating() const {
  const double g = normalGravity_mps2(state_.latitude_rad, state_.height_m);
  ImuRatesFrd mean;
  mean.specific_force_frd_mps2 = stationarity_.meanSpecificForceFrd();
  const Eigen::Vector3d f_ned =
      state_.q_ned_from_frd * compensateImu(mean, state_.imu_errors).specific_force_frd_mps2;
  const CovarianceMatrix& p = ekf_.covariance();
  const double bias_sigma =
      std::sqrt(std::max(p(StateIndex::kAccelBias, StateIndex::kAccelBias),
                         p(StateIndex::kAccelBias + 1, StateIndex::kAccelBias + 1)));
  const double tilt_sigma =
      std::sqrt(std::max(p(StateIndex::kAttitude, StateIndex::kAttitude),
                         p(StateIndex::kAttitude + 1, StateIndex::kAttitude + 1)));
  const double allowed =
      params_.stationarity.max_horizontal_accel_mps2 + 3.0 * (bias_sigma + g * tilt_sigma);
  return f_ned.head<2>().norm() > allowed;
}

void InsGnssCore::constraintUpdates() {
  const Time t = state_.t;
  // An IMU-only detector cannot tell a smooth cruise from a stop: trust it only at low speed.
  const bool stationary =
      stationarity_.isStationary(t, state_.imu_errors.gyro_bias_frd_radps) &&
      (stationarity_.usesVehicleSpeed(t) ||
       (state_.velocity_ned_mps.norm() <= params_.zupt_max_filter_speed_mps && !accelerating()));
  if (stationary && !was_stationary_) zihr_rates_.reset(t);
  was_stationary_ = stationary;
  if (stationary) {
    if (params_.use_zihr) zihrUpdate();
    if (!initialized_ || t - last_zupt_t_ < params_.zupt_update_interval_s) return;
    last_zupt_t_ = t;
    flushCovariance();
    if (params_.use_zupt && initialized_)
      fuse(zuptMeasurement(state_, params_.zupt_sigma_mps), t, params_.gate_constraints);
    return;
  }
  if (!params_.use_nhc || t - last_nhc_t_ < params_.nhc_update_interval_s) return;
  const double forward_speed =
      constraintPointVelocityVehicleFrame(state_, mounting_, current_raw_).x();
  if (std::abs(forward_speed) < params_.nhc_min_speed_mps) return;
  last_nhc_t_ = t;
  flushCovariance();
  if (!initialized_) return;
  fuse(nhcMeasurement(state_, mounting_, current_raw_, params_.nhc_sigma_lateral_mps,
                      params_.nhc_sigma_vertical_mps),
       t, params_.gate_constraints);
}

}  // namespace ins_ndt_fdie::ins
