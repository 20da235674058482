/** @brief InsGnssFilter plugin implementation: event adapters around InsGnssCore. */
#include "ins_gnss_filter.h"

#include <ins_ndt_fdie/attitude.h>
#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/gnss_lockout_event.h>
#include <ins_ndt_fdie/trajectory.h>

#include <mrpt/core/format.h>

#include <filesystem>

namespace ins_ndt_fdie {

IMPLEMENTS_MRPT_OBJECT(InsGnssFilter, PluginBase, ins_ndt_fdie)

namespace fs = std::filesystem;

void InsGnssFilter::initialize(const mrpt::containers::yaml& params,
                               const PipelineContext& context) {
  params_ = loadParams<InsGnssFilterParams>(params, name() + ".params");
  if (!params_.rts_solution_name.empty()) params_.filter.store_forward_pass = true;
  if (params_.filter.state_history_s < params_.filter.max_measurement_latency_s)
    throw ConfigError(name() + ".params: filter.state_history_s (" +
                      std::to_string(params_.filter.state_history_s) +
                      " s) must cover filter.max_measurement_latency_s (" +
                      std::to_string(params_.filter.max_measurement_latency_s) +
                      " s): a late measurement needs the state at its stamp");
  if (const auto from_tf =
          lookupStaticTransform(context.static_transforms, params_.imu_frame, params_.gnss_frame);
      from_tf && !params_.gnss_frame.empty()) {
    const Eigen::Vector3d lever_arm = from_tf->translation();
    params_.filter.lever_arm_imu_to_gnss_m = {lever_arm.x(), lever_arm.y(), lever_arm.z()};
    logFmt(mrpt::system::LVL_INFO, "GNSS lever arm from the data's %s <- %s: %.3f %.3f %.3f",
           params_.imu_frame.c_str(), params_.gnss_frame.c_str(), lever_arm.x(), lever_arm.y(),
           lever_arm.z());
  }
  core_ = std::make_unique<ins::InsGnssCore>(params_.filter);
  lockouts_.emplace(params_.filter.gate.lockout_rejection_count);
  datum_ = context.datum;
  if (datum_.isSet()) core_->setDatum(datum_.origin());
  if (!params_.initial_state_from_reference.empty()) {
    fs::path path = params_.initial_state_from_reference;
    if (path.is_relative()) path = fs::path(context.config_dir) / path;
    initializeFromReferenceFile(path.string());
  }
  if (params_.write_decisions_csv && !context.output_dir.empty()) {
    fs::create_directories(context.output_dir);
    const fs::path path =
        fs::path(context.output_dir) / ("fault_isolation_" + params_.solution_name + ".csv");
    decisions_csv_ = std::make_unique<std::ofstream>(path);
    if (!*decisions_csv_) throw std::runtime_error("cannot write " + path.string());
    *decisions_csv_ << "time_s,update,dim,lambda,threshold,accepted,reason,r_inflation,"
                       "noise_scale,covariance_inflation\n";
  }
}

void InsGnssFilter::initializeFromReferenceFile(const std::string& path) {
  const Trajectory reference = readTrajectoryCsv(path);
  if (reference.empty()) throw ConfigError(path + ": the reference has no epoch");
  const TrajectoryRecord& first = reference.front();
  ensureDatum(first.position);
  NavState nav;
  nav.t = first.time_s;
  nav.position_enu_m = datum_.toEnu(first.position);
  nav.velocity_enu_mps = {first.vel_east_mps, first.vel_north_mps, first.vel_up_mps};
  nav.attitude = enuFluFromEulerNed({first.roll_deg, first.pitch_deg, first.heading_deg});
  if (!nav.velocity_enu_mps.allFinite() || !nav.attitude.coeffs().allFinite())
    throw ConfigError(path + ": the first epoch needs velocity and attitude");
  core_->initializeFromReference(nav);
  logFmt(mrpt::system::LVL_INFO, "initial state from the reference epoch %.3f of %s", nav.t,
         path.c_str());
}

void InsGnssFilter::ensureDatum(const Geodetic& candidate) {
  if (core_->hasDatum()) return;
  datum_.setIfUnset(candidate);  // the pipeline's shared datum, unless another plugin set it
  core_->setDatum(datum_.origin());
}

void InsGnssFilter::onImu(const ImuEvent& e) {
  core_->processImu(e.sample);
  last_imu_t_ = e.sample.t;
  if (!aligned_t_ && core_->isInitialized()) aligned_t_ = e.sample.t;
  publishOutputs(e.sample.t);
}

bool InsGnssFilter::gnssExcluded() const {
  return params_.gnss_fusion == "alignment_only" && aligned_t_ && core_->isInitialized() &&
         last_imu_t_ - *aligned_t_ >= params_.gnss_excluded_after_alignment_s;
}

void InsGnssFilter::onGnssFix(const GnssFixEvent& e) {
  if (e.fix.isValid() && std::isfinite(e.fix.latitude_deg) && std::abs(e.fix.latitude_deg) <= 90.0)
    ensureDatum({e.fix.latitude_deg, e.fix.longitude_deg, e.fix.height_m});
  if (gnssExcluded()) {
    ++gnss_not_fused_;
  } else {
    core_->processGnssFix(e.fix);
  }
  writeDecisions();
}

void InsGnssFilter::onGnssVelocity(const GnssVelocityEvent& e) {
  if (gnssExcluded()) {
    ++gnss_not_fused_;
    return;
  }
  core_->processGnssVelocity(e.velocity);
}

void InsGnssFilter::onWheelSpeed(const WheelSpeedEvent& e) { core_->processWheelSpeed(e.speed); }

void InsGnssFilter::onLidarScan(const LidarScanEvent& e) {
  if (!params_.lidar_motion_source.empty()) core_->requestPoseClone(e.scan->t);
}

namespace {
/** Empty when the covariance can weight a measurement, else what is wrong with it. */
std::string covarianceProblem(const Eigen::Matrix<double, 6, 6>& c) {
  if (!c.allFinite()) return "covariance_not_finite";
  Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(0.5 * (c + c.transpose()));
  return llt.info() == Eigen::Success ? "" : "covariance_not_positive_definite";
}
}  // namespace

void InsGnssFilter::fuseLidarMotion(const ScanMatch& match) {
  const auto skip = [this](const std::string& reason) { ++lidar_motion_skips_[reason]; };
  if (!match.converged) return skip("not_converged");
  if (!match.body_in_map.matrix().allFinite()) return skip("pose_not_finite");
  if (const std::string problem = covarianceProblem(match.registration_covariance);
      !problem.empty())
    return skip(problem);
  const std::optional<ScanMatch> anchor = lidar_motion_anchor_;
  lidar_motion_anchor_ = match;
  if (!anchor) return skip("first_registration");
  if (anchor->window_id != match.window_id) return skip("window_restarted");
  if (!(match.t > anchor->t)) return skip("not_after_previous");
  if (match.t - anchor->t > params_.lidar_motion_max_interval_s) return skip("interval_too_long");
  Eigen::Matrix<double, 6, 6> covariance =
      params_.lidar_motion_covariance_scale * match.registration_covariance;
  const double min_var_m = std::pow(params_.lidar_motion_min_sigma_m, 2);
  const double min_var_rad = std::pow(params_.lidar_motion_min_sigma_deg * M_PI / 180.0, 2);
  for (int i = 0; i < 6; ++i) covariance(i, i) += i < 3 ? min_var_m : min_var_rad;
  const ins::RelativePose motion =
      ins::relativePoseFromMap(anchor->body_in_map, match.body_in_map, covariance);
  if (!core_->fuseLidarMotion(anchor->t, match.t, motion)) skip("pose_not_cloned");
}

void InsGnssFilter::onScanMatch(const ScanMatchEvent& e) {
  if (!params_.lidar_motion_source.empty() && e.source == params_.lidar_motion_source)
    fuseLidarMotion(e.match);
  if (!params_.fuse_lidar_pose || !e.match.converged) return;
  if (!params_.lidar_pose_source.empty() && e.source != params_.lidar_pose_source) return;
  Eigen::Matrix<double, 6, 6> covariance = e.match.covariance;
  const double min_var_m = std::pow(params_.lidar_pose_min_sigma_m, 2);
  const double min_var_rad = std::pow(params_.lidar_pose_min_sigma_deg * M_PI / 180.0, 2);
  for (int i = 0; i < 6; ++i)
    covariance(i, i) = std::max(covariance(i, i), i < 3 ? min_var_m : min_var_rad);
  core_->fusePose(e.match.t, e.match.body_in_map.translation(),
                  Eigen::Quaterniond(e.match.body_in_map.linear()), covariance);
  ++lidar_poses_fused_;
}

void InsGnssFilter::publishOutputs(Time t) {
  if (!core_->isInitialized()) return;
  const bool nav_due = params_.nav_state_rate_hz <= 0.0 ||
                       t - last_nav_state_t_ >= 1.0 / params_.nav_state_rate_hz - 1e-9;
  const bool solution_due = t - last_solution_t_ >= 1.0 / params_.solution_rate_hz - 1e-9;
  if (!nav_due && !solution_due) return;
  const std::optional<NavState> nav = core_->navState();
  if (!nav) return;
  if (nav_due) {
    last_nav_state_t_ = t;
    publishEvent(NavStateEvent(name(), *nav));
  }
  // The epochs keep the schedule from the alignment on, published or not: a GNSS-excluded
  // filter's epochs then fall on those of the filters it is compared with.
  if (solution_due) last_solution_t_ = t;
  if (solution_due && (params_.gnss_fusion == "all" || gnssExcluded())) {
    NavSolution s;
    s.solution = params_.solution_name;
    s.state = *nav;
    s.has_velocity = s.has_attitude = true;
    ++solutions_published_;
    publishEvent(NavSolutionEvent(s));
  }
}

void InsGnssFilter::writeDecisions() {
  const std::vector<ins::UpdateDecision> decisions = core_->takeDecisions();
  for (const ins::LockoutTransition& lock : lockouts_->add(decisions))
    publishEvent(GnssLockoutEvent(name(), lock.t, lock.started, lock.kind));
  if (!decisions_csv_) return;
  for (const auto& d : decisions) {
    char line[256];
    std::snprintf(line, sizeof(line), "%.4f,%s,%d,%.4f,%.4f,%d,%s,%.3f,%.3f,%.3f\n", d.t,
                  ins::toString(d.kind), d.dim, d.lambda, d.threshold, d.accepted ? 1 : 0,
                  ins::toString(d.reason), d.r_inflation, d.noise_scale, d.covariance_inflation);
    *decisions_csv_ << line;
  }
}

void InsGnssFilter::onEndOfData(const EndOfDataEvent&) {
  writeDecisions();
  if (!params_.rts_solution_name.empty() && core_->isInitialized()) publishSmoothed();
}

void InsGnssFilter::publishSmoothed() {
  const std::vector<ins::SmoothedEpoch> smoothed = core_->smooth();
  const ins::MapFrame map_frame(datum_.origin());
  Time last_t = -1e300;
  for (const ins::SmoothedEpoch& epoch : smoothed) {
    if (epoch.t - last_t < 1.0 / params_.solution_rate_hz - 1e-9) continue;
    last_t = epoch.t;
    NavSolution s;
    s.solution = params_.rts_solution_name;
    s.state = map_frame.toNavState(epoch.state, epoch.covariance);
    s.state.t = epoch.t;
    s.has_velocity = s.has_attitude = true;
    publishEvent(NavSolutionEvent(s));
  }
  logFmt(mrpt::system::LVL_INFO, "RTS smoother: %zu epochs", smoothed.size());
}

std::optional<NavState> InsGnssFilter::stateAt(Time t) const { return core_->stateAt(t); }

HealthReport InsGnssFilter::health() const {
  HealthReport h;
  const ins::FilterCounters& c = core_->counters();
  h.values["initialized"] = core_->isInitialized() ? "true" : "false";
  h.values["imu_samples"] = std::to_string(c.imu_samples);
  h.values["imu_gaps"] = std::to_string(c.imu_gaps);
  const ins::ImuGapSummary& gaps = core_->imuGaps();
  h.values["imu_gap_longest_s"] = mrpt::format("%.3f", gaps.longest_s);
  h.values["imu_skipped"] = std::to_string(c.imu_nonfinite_skipped + c.imu_backwards_skipped);
  h.values["imu_saturated_skipped"] = std::to_string(c.imu_saturated_skipped);
  h.values["fixes_received"] = std::to_string(c.fixes_received);
  h.values["gnss_velocities_horizontal_only"] = std::to_string(c.gnss_velocities_horizontal_only);
  h.values["gnss_velocity_latency_s"] = mrpt::format("%.3f", core_->gnssVelocityLatency_s());
  h.values["vehicle_speed_latency_s"] = mrpt::format("%.3f", core_->vehicleSpeedLatency_s());
  h.values["updates_accepted"] = std::to_string(c.updates_accepted);
  h.values["updates_rejected"] = std::to_string(c.updates_rejected);
  h.values["lockout_readmissions"] = std::to_string(c.lockout_readmissions);
  h.values["gnss_lockouts"] = std::to_string(lockouts_->lockouts());
  h.values["gnss_locked_out"] = lockouts_->lockedOut() ? "true" : "false";
  if (params_.gnss_fusion != "all") h.values["gnss_not_fused"] = std::to_string(gnss_not_fused_);
  h.values["divergences"] = std::to_string(c.divergences);
  h.values["lidar_poses_fused"] = std::to_string(lidar_poses_fused_);
  h.values["lidar_motions_fused"] = std::to_string(c.lidar_motions_fused);
  h.values["lidar_motions_rejected"] = std::to_string(c.lidar_motions_rejected);
  h.values["pose_clones"] = std::to_string(c.pose_clones);
  h.values["pose_clones_late_skipped"] = std::to_string(c.pose_clones_late_skipped);
  h.values["pose_clones_dropped"] = std::to_string(c.pose_clones_dropped);
  for (const auto& [reason, count] : lidar_motion_skips_)
    h.values["lidar_motions_skipped_" + reason] = std::to_string(count);
  h.values["stationary"] = core_->isStationary() ? "true" : "false";
  if (!core_->isInitialized()) {
    h.level = HealthLevel::kWarn;
    h.reason = "not aligned yet";
  } else if (c.divergences > 0) {
    h.level = HealthLevel::kWarn;
    h.reason = "the filter diverged and was re-initialized";
  } else if (gaps.longest_s >= params_.filter.imu_gap_warn_s) {
    h.level = HealthLevel::kWarn;
    h.reason = mrpt::format(
        "no usable IMU data for %.2f s up to t=%.2f (gap or saturated "
        "samples): bridged by interpolation, covariance inflated",
        gaps.longest_s, gaps.longest_at_t);
  }
  return h;
}

mrpt::containers::yaml InsGnssFilter::defaultParams() const {
  return paramsToYaml(InsGnssFilterParams{});
}

}  // namespace ins_ndt_fdie
