/** @brief INS/GNSS core: IMU path (checks, mechanization, covariance), divergence, history. */
#include "ins_gnss_core.h"

#include <ins_ndt_fdie/earth_model.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ins_ndt_fdie::ins {
namespace {

Eigen::Vector3d vector3(const std::vector<double>& v) { return {v.at(0), v.at(1), v.at(2)}; }

StateHistoryRecord toHistory(const InsState& s) {
  StateHistoryRecord r;
  r.t = s.t;
  r.latitude_rad = s.latitude_rad;
  r.longitude_rad = s.longitude_rad;
  r.height_m = s.height_m;
  r.velocity_ned_mps = s.velocity_ned_mps;
  r.q_ned_from_frd = s.q_ned_from_frd;
  return r;
}

InsState fromHistory(const StateHistoryRecord& r, const InsState& errors_from) {
  InsState s = errors_from;
  s.t = r.t;
  s.latitude_rad = r.latitude_rad;
  s.longitude_rad = r.longitude_rad;
  s.height_m = r.height_m;
  s.velocity_ned_mps = r.velocity_ned_mps;
  s.q_ned_from_frd = r.q_ned_from_frd;
  return s;
}

}  // namespace

InsGnssCore::InsGnssCore(const InsGnssParams& params)
    : params_(params),
      noise_(processNoiseFromParams(params)),
      ekf_(noise_, params.gate),
      stationarity_(params.stationarity),
      imu_flat_tops_(params.imu_saturation_min_duration_s),
      gnss_position_noise_scales_(kFixStatusClasses, PositionNoiseScales(params.gnss_noise_scale)),
      gnss_velocity_noise_scale_(params.gnss_noise_scale),
      lidar_motion_noise_scale_(params.lidar_motion_noise_scale),
      propagated_velocity_(
          params.latency_estimate.window_s + params.latency_estimate.max_pair_interval_s +
          std::max({params.latency_estimate.max_latency_s, params.gnss_velocity_latency_s,
                    params.vehicle_speed_latency_s}) +
          1.0),
      gnss_velocity_latency_(params.latency_estimate, params.gnss_velocity_latency_s),
      vehicle_speed_latency_(params.latency_estimate, params.vehicle_speed_latency_s) {
  imu_samples_.quadratic = params.imu_rate_interpolation == "quadratic";
  imu_samples_.max_quadratic_interval_s = params.imu_max_gap_s;
  mounting_.c_vehicle_from_imu = vehicleFromImuFrd(params.imu_mounting_rpy_deg);
  mounting_.lever_arm_imu_to_constraint_point_frd_m =
      frdFromFlu(vector3(params.lever_arm_imu_to_rear_axle_m));
  lever_arm_imu_to_gnss_frd_m_ = frdFromFlu(vector3(params.lever_arm_imu_to_gnss_m));
  state_.vehicle_speed_scale = params.vehicle_speed_scale_initial;
}

InsGnssCore::~InsGnssCore() = default;

void InsGnssCore::setDatum(const Geodetic& origin) {
  datum_ = origin;
  map_frame_ = std::make_unique<MapFrame>(origin);
}

void InsGnssCore::setDivergenceHook(std::function<void(const DivergenceReport&)> hook) {
  divergence_hook_ = std::move(hook);
}

void InsGnssCore::initializeFromReference(const NavState& nav) {
  if (!map_frame_) throw std::logic_error("initializeFromReference: the datum is not set");
  InsState errors;
  errors.vehicle_speed_scale = params_.vehicle_speed_scale_initial;
  const InsState s = map_frame_->fromNavState(nav, errors);
  InitialUncertainty u;
  const double deg = kDegToRad;
  u.position_covariance_ned_m2 =
      Eigen::Matrix3d::Identity() * std::pow(params_.initial_position_sigma_m, 2);
  u.velocity_covariance_ned_m2ps2 =
      Eigen::Matrix3d::Identity() * std::pow(params_.initial_velocity_sigma_mps, 2);
  u.roll_pitch_sigma_rad = params_.initial_roll_pitch_sigma_deg * deg;
  u.heading_sigma_rad = params_.initial_heading_sigma_deg * deg;
  CovarianceMatrix p = initialCovariance(params_, u);
  if ((nav.covariance.diagonal().array() >= 0.0).all() && nav.covariance.allFinite()) {
    // Map-frame blocks back into the local NED axes of the state.
    const Eigen::Matrix3d ned_from_map = map_frame_->mapFromLocalNed(s).transpose();
    Eigen::Matrix<double, 9, 9> rotation = Eigen::Matrix<double, 9, 9>::Zero();
    for (int b = 0; b < 3; ++b) rotation.block<3, 3>(3 * b, 3 * b) = ned_from_map;
    p.topLeftCorner<9, 9>() = rotation * nav.covariance * rotation.transpose();
  }
  startFilter(s, p);
}

void InsGnssCore::startFilter(const InsState& state, const CovarianceMatrix& covariance) {
  state_ = state;
  ekf_.setCovariance(covariance);
  ekf_.resetGate();
  ekf_.discardPendingSteps();  // a half-accumulated Phi of the previous run is meaningless now
  initialized_ = true;
  last_healthy_state_ = state;
  has_healthy_state_ = true;
  current_raw_ = imu_samples_.ratesAt(state.t);
  was_stationary_ = false;
  if (params_.store_forward_pass) forward_pass_.startSegment(state_, ekf_.covariance());
  recordHistory();
}

bool InsGnssCore::acceptImuSample(const ImuSample& sample) {
  if (!std::isfinite(sample.t) || !sample.specific_force_mps2.allFinite() ||
      !sample.angular_rate_radps.allFinite()) {
    ++counters_.imu_nonfinite_skipped;
    return false;
  }
  if (have_imu_ && sample.t <= last_imu_t_) {
    ++counters_.imu_backwards_skipped;
    return false;
  }
  if (imu_flat_tops_.saturated(sample.t, sample.specific_force_mps2, sample.angular_rate_radps,
                               was_stationary_)) {
    ++counters_.imu_saturated_skipped;
    return false;
  }
  ++counters_.imu_samples;
  return true;
}

void InsGnssCore::processImu(const ImuSample& sample) {
  if (!acceptImuSample(sample)) return;
  const ImuRatesFrd raw = imuRatesFromSample(sample);
  stationarity_.addImu(raw);
  const Time previous_t = have_imu_ ? last_imu_t_ : raw.t;
  imu_samples_.push(raw);
  last_imu_t_ = raw.t;
  have_imu_ = true;
  if (!initialized_ || raw.t <= state_.t) {
    if (stationarity_.imuDetectorStationary(state_.imu_errors.gyro_bias_frd_radps)) {
      static_leveling_ = levelingFromSpecificForce(stationarity_.meanSpecificForceFrd());
    }
    current_raw_ = raw;
    return;
  }
  const Time gap_from_t = std::max(state_.t, previous_t);
  if (raw.t - gap_from_t > params_.imu_max_gap_s) recordImuGap(gap_from_t, raw.t);
  applyDueMeasurements(raw.t);
  integrateTo(raw.t);
  if (!initialized_) return;
  constraintUpdates();
  checkDivergence();
  if (initialized_) recordHistory();
}

void InsGnssCore::integrateTo(Time t_target) {
  while (initialized_ && state_.t < t_target) {
    const Time step_end = std::min(t_target, state_.t + params_.imu_max_step_s);
    const ImuStep step =
        compensateImuStep(imu_samples_.step(state_.t, step_end), state_.imu_errors);
    const Time step_start = state_.t;
    const Eigen::Vector3d velocity_before = state_.velocity_ned_mps;
    const StrapdownStepInfo info = strapdownStep(step, state_);
    if (noise_.gnss_error_time_constant_s > 0.0)  // the Gauss-Markov mean decays
      state_.gnss_error_ned_m *=
          std::exp(-(state_.t - step_start) / noise_.gnss_error_time_constant_s);
    propagated_velocity_.add(state_.t, state_.velocity_ned_mps - velocity_before);
    ekf_.accumulateStep(state_, info);
    if (step_start < imu_gaps_.to_t && state_.t > imu_gaps_.from_t) {
      addImuGapNoise(step_start, state_.t);
    } else if (ekf_.pendingDurationSeconds() >= params_.covariance_propagation_interval_s - 1e-9) {
      flushCovariance();
    }
  }
  current_raw_ = imu_samples_.ratesAt(state_.t);
}

void InsGnssCore::recordImuGap(Time from_t, Time to_t) {
  ++counters_.imu_gaps;
  imu_gaps_.from_t = from_t;
  imu_gaps_.to_t = to_t;
  if (to_t - from_t > imu_gaps_.longest_s) {
    imu_gaps_.longest_s = to_t - from_t;
    imu_gaps_.longest_at_t = to_t;
  }
}

void InsGnssCore::addImuGapNoise(Time a, Time b) {
  const double inside_s = std::min(b, imu_gaps_.to_t) - std::max(a, imu_gaps_.from_t);
  flushCovariance();  // the noise enters at the step's end, after its Phi
  if (!initialized_ || !(inside_s > 0.0)) return;
  const double velocity = std::pow(params_.imu_gap_velocity_noise_mps_per_sqrt_s, 2);
  const double roll_pitch =
      std::pow(params_.imu_gap_roll_pitch_noise_deg_per_sqrt_s * kDegToRad, 2);
  const double heading = std::pow(params_.imu_gap_heading_noise_deg_per_sqrt_s * kDegToRad, 2);
  Eigen::Matrix<double, 9, 1> variance;
  variance << 0.0, 0.0, 0.0, velocity, velocity, velocity, roll_pitch, roll_pitch, heading;
  ekf_.addNavigationNoise(variance * inside_s);
}

void InsGnssCore::flushCovariance() {
  if (!ekf_.hasPendingSteps()) return;
  const CovarianceMatrix phi = ekf_.propagateCovariance();
  if (params_.store_forward_pass) forward_pass_.addPropagation(phi);
  // The Cholesky test costs as much as the propagation itself: run it about once per second
  // of data (and whenever the cheap test fails); NaN and negative variances are caught always.
  const bool full_check = state_.t - last_full_covariance_check_t_ >= 1.0;
  if (full_check) last_full_covariance_check_t_ = state_.t;
  if (!isFinite(state_)) {
    handleDivergence("nonfinite_state");
  } else if (!ekf_.covarianceLooksSane() || (full_check && !ekf_.covarianceHealthy())) {
    handleDivergence("covariance_not_positive_definite");
  } else if (full_check) {
    last_healthy_state_ = state_;  // only a fully checked state is a restart point
    has_healthy_state_ = true;
  }
}

void InsGnssCore::checkDivergence() {
  if (!initialized_) return;
  if (!isFinite(state_)) handleDivergence("nonfinite_state");
}

void InsGnssCore::handleDivergence(const std::string& reason) {
  ++counters_.divergences;
  DivergenceReport report;
  report.t = std::isfinite(state_.t) ? state_.t : last_imu_t_;
  report.reason = reason;
  if (has_healthy_state_ && isFinite(last_healthy_state_)) {
    // Restart from the last healthy nominal state at the current time with the initial
    // uncertainty: the GNSS updates then pull it back (the innovation gate is reset too).
    InsState restart = last_healthy_state_;
    restart.t = report.t;
    InitialUncertainty u;
    u.position_covariance_ned_m2 =
        Eigen::Matrix3d::Identity() * std::pow(params_.initial_position_sigma_m, 2);
    u.velocity_covariance_ned_m2ps2 =
        Eigen::Matrix3d::Identity() * std::pow(params_.initial_velocity_sigma_mps, 2);
    u.roll_pitch_sigma_rad = params_.initial_roll_pitch_sigma_deg * kDegToRad;
    u.heading_sigma_rad = params_.initial_heading_sigma_deg * kDegToRad;
    startFilter(restart, initialCovariance(params_, u));
    ++counters_.reinitializations;
    report.recovered = true;
  } else {
    initialized_ = false;  // back to the initial alignment
    pending_.clear();
  }
  if (divergence_hook_) divergence_hook_(report);
}

void InsGnssCore::recordHistory() {
  if (params_.state_history_s <= 0.0) return;
  if (!history_.empty() && history_.back().t >= state_.t) {
    while (!history_.empty() && history_.back().t >= state_.t) history_.pop_back();
  }
  history_.push_back(toHistory(state_));
  while (history_.size() > 2 && history_.front().t < state_.t - params_.state_history_s) {
    history_.pop_front();
  }
}

std::optional<InsState> InsGnssCore::insStateAt(Time t) const {
  if (history_.empty() || t < history_.front().t || t > history_.back().t) return std::nullopt;
  const auto after =
      std::lower_bound(history_.begin(), history_.end(), t,
                       [](const StateHistoryRecord& r, Time value) { return r.t < value; });
  if (after->t == t || after == history_.begin()) return fromHistory(*after, state_);
  const StateHistoryRecord& a = *(after - 1);
  const StateHistoryRecord& b = *after;
  const double w = (t - a.t) / (b.t - a.t);
  StateHistoryRecord r;
  r.t = t;
  r.latitude_rad = a.latitude_rad + w * (b.latitude_rad - a.latitude_rad);
  r.longitude_rad = a.longitude_rad + w * (b.longitude_rad - a.longitude_rad);
  r.height_m = a.height_m + w * (b.height_m - a.height_m);
  r.velocity_ned_mps = a.velocity_ned_mps + w * (b.velocity_ned_mps - a.velocity_ned_mps);
  r.q_ned_from_frd = a.q_ned_from_frd.slerp(w, b.q_ned_from_frd);
  return fromHistory(r, state_);
}

std::optional<NavState> InsGnssCore::stateAt(Time t) const {
  if (!map_frame_) return std::nullopt;
  const std::optional<InsState> s = insStateAt(t);
  if (!s) return std::nullopt;
  NavState nav = map_frame_->toNavState(*s, ekf_.covariance());
  if (t != state_.t) nav.covariance.setConstant(-1.0);  // only known at the filter time
  return nav;
}

std::optional<NavState> InsGnssCore::navState() const {
  if (!initialized_ || !map_frame_) return std::nullopt;
  return map_frame_->toNavState(state_, ekf_.covariance());
}

bool InsGnssCore::isStationary() const { return was_stationary_; }

std::vector<UpdateDecision> InsGnssCore::takeDecisions() {
  std::vector<UpdateDecision> out;
  out.swap(decisions_);
  return out;
}

void InsGnssCore::recordDecision(const UpdateDecision& decision) {
  if (static_cast<int>(decisions_.size()) >= params_.max_decision_records) {
    ++counters_.decisions_dropped;
    return;
  }
  decisions_.push_back(decision);
}

}  // namespace ins_ndt_fdie::ins
