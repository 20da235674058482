/** @brief NdtMatcher plugin adapter: params, events in, scans waiting for priors, outputs, health.
 */
#include "ndt_matcher.h"

#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/log_throttle.h>

#include <filesystem>

namespace ins_ndt_fdie {

IMPLEMENTS_MRPT_OBJECT(NdtMatcher, PluginBase, ins_ndt_fdie)

void NdtMatcher::initialize(const mrpt::containers::yaml& params, const PipelineContext& context) {
  params_ = loadParams<NdtMatcherParams>(params, name() + ".params");
  prior_mode_ = params_.prior == "nav_state" ? PriorMode::kNavState : PriorMode::kConstantVelocity;
  selection_ = params_.selection == "auto"   ? Selection::kAuto
               : params_.selection == "pure" ? Selection::kPure
                                             : Selection::kIdm;
  initial_guess_ =
      params_.initial_guess == "propagated" ? InitialGuess::kPropagated : InitialGuess::kPrior;
  for (const std::string& problem : {params_.preprocessing.check(), params_.matcher.check()})
    if (!problem.empty()) throw ConfigError(name() + ".params: " + problem);
  sensor_in_body_ =
      mountingTransform(params_.lever_arm_body_to_lidar_m, params_.boresight_body_to_lidar_rpy_deg);
  if (const auto from_tf =
          lookupStaticTransform(context.static_transforms, params_.base_frame, params_.lidar_frame);
      from_tf && !params_.lidar_frame.empty()) {
    sensor_in_body_ = *from_tf;
    logFmt(mrpt::system::LVL_INFO, "LiDAR mounting from the data's %s <- %s transform",
           params_.base_frame.c_str(), params_.lidar_frame.c_str());
  }
  if (params_.mapping_fdi && prior_mode_ != PriorMode::kNavState)
    throw ConfigError(name() +
                      ".params.mapping_fdi: needs prior nav_state (the FDI compares "
                      "the NDT pose's change with the prior's)");
  fdi_ = fdie::MappingFdi(params_.fdi);
  window_ = std::make_unique<SlidingWindowNdt>(params_.matcher);
  if (params_.write_per_scan_csv && !context.output_dir.empty()) {
    std::filesystem::create_directories(context.output_dir);
    const auto path =
        std::filesystem::path(context.output_dir) / ("ndt_scans_" + params_.solution_name + ".csv");
    csv_ = std::make_unique<NdtScanCsvWriter>(path.string());
  }
}

void NdtMatcher::onNavState(const NavStateEvent& e) {
  if (!params_.prior_source.empty() && e.source != params_.prior_source) return;
  Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
  body.linear() = e.state.attitude.normalized().toRotationMatrix();
  body.translation() = e.state.position_enu_m;
  nav_states_.add(e.state.t, body);
  const Eigen::Vector3d variances = e.state.covariance.diagonal().head<3>();
  prior_position_std_m_ = variances.minCoeff() < 0.0 ? -1.0 : std::sqrt(variances.maxCoeff());
  const Eigen::Vector3d attitude_variances = e.state.covariance.diagonal().tail<3>();
  prior_attitude_std_deg_ = attitude_variances.minCoeff() < 0.0
                                ? -1.0
                                : std::sqrt(attitude_variances.maxCoeff()) * 180.0 / M_PI;
  prior_pose_covariance_.topLeftCorner<3, 3>() = e.state.covariance.topLeftCorner<3, 3>();
  prior_pose_covariance_.topRightCorner<3, 3>() = e.state.covariance.topRightCorner<3, 3>();
  prior_pose_covariance_.bottomLeftCorner<3, 3>() = e.state.covariance.bottomLeftCorner<3, 3>();
  prior_pose_covariance_.bottomRightCorner<3, 3>() = e.state.covariance.bottomRightCorner<3, 3>();
  processReadyScans(false);
}

void NdtMatcher::onLidarScan(const LidarScanEvent& e) {
  ++scans_in_;
  pending_.push_back(e.scan);
  if (pending_.size() > static_cast<size_t>(params_.max_pending_scans)) {
    pending_.pop_front();
    if (isPowerOfTen(++scans_dropped_))  // counted in the health; logged 1, 10, 100, ... times
      logFmt(mrpt::system::LVL_WARN,
             "too many scans waiting for priors: dropped the oldest (%zu so far)", scans_dropped_);
  }
  processReadyScans(false);
}

void NdtMatcher::onEndOfData(const EndOfDataEvent&) { processReadyScans(true); }

void NdtMatcher::processReadyScans(bool flush) {
  while (!pending_.empty()) {
    const LidarScan& scan = *pending_.front();
    const bool covered = prior_mode_ == PriorMode::kConstantVelocity ||
                         nav_states_.newest() >= sweepEnd(scan) ||
                         nav_states_.newest() >= scan.t + params_.max_scan_wait_s;
    if (!covered && !flush) return;
    processScan(scan);
    pending_.pop_front();
  }
}

std::optional<Eigen::Isometry3d> NdtMatcher::priorBodyPose(Time t) const {
  if (prior_mode_ == PriorMode::kNavState) return nav_states_.at(t);
  // Extrapolates the registered motion averaged over constant_velocity_baseline_s.
  return registered_.extrapolated(t, params_.constant_velocity_baseline_s);
}

SensorPoseAt NdtMatcher::sensorPoseAt() const {
  return [this](Time t) -> std::optional<Eigen::Isometry3d> {
    const auto body = priorBodyPose(t);
    if (!body) return std::nullopt;
    return sensorInMap(*body, sensor_in_body_);
  };
}

void NdtMatcher::publish(const ScanMatch& m) {
  scans_matched_ += m.matched;
  scans_converged_ += m.converged;
  scans_idm_ += m.used_idm;
  last_total_ms_ = m.total_ms;
  last_reason_ = m.reason;
  if (csv_) csv_->write(m);
  publishEvent(ScanMatchEvent(name(), m));
  NavSolution s;
  s.solution = params_.solution_name;
  s.state.t = m.t;
  s.state.position_enu_m = m.body_in_map.translation();
  s.state.attitude = Eigen::Quaterniond(m.body_in_map.linear());
  s.has_attitude = true;
  if (m.converged) {
    s.state.covariance.topLeftCorner<3, 3>() = m.covariance.topLeftCorner<3, 3>();
    s.state.covariance.bottomRightCorner<3, 3>() = m.covariance.bottomRightCorner<3, 3>();
  }
  publishEvent(NavSolutionEvent(s));
}

HealthReport NdtMatcher::health() const {
  HealthReport h;
  h.values["scans_in"] = std::to_string(scans_in_);
  h.values["scans_matched"] = std::to_string(scans_matched_);
  h.values["scans_converged"] = std::to_string(scans_converged_);
  h.values["scans_idm"] = std::to_string(scans_idm_);
  h.values["scans_without_prior"] = std::to_string(scans_without_prior_);
  h.values["scans_dropped_waiting"] = std::to_string(scans_dropped_);
  h.values["scans_not_deskewed"] = std::to_string(scans_not_deskewed_);
  h.values["scans_prior_uncertain"] = std::to_string(scans_prior_uncertain_);
  h.values["scans_restarted"] = std::to_string(scans_restarted_);
  h.values["last_total_ms"] = std::to_string(last_total_ms_);
  h.values["last_reason"] = last_reason_;
  h.values["covariance_invalid"] = std::to_string(covariance_invalid_);
  h.values["scans_geometrically_degenerate"] = std::to_string(scans_geometrically_degenerate_);
  for (const auto& [key, count] : fdi_counts_) h.values["fdi." + key] = std::to_string(count);
  if (scans_matched_ > 0 && scans_converged_ < 0.8 * scans_matched_) {
    h.level = HealthLevel::kWarn;
    h.reason = "fewer than 80% of the registrations converged";
  } else if (scans_without_prior_ + scans_dropped_ > 0) {
    h.level = HealthLevel::kWarn;
    h.reason = "scans were skipped (no prior or too many waiting)";
  }
  return h;
}

void NdtMatcher::flagGeometricDegeneracy(const PointCloudXYZ& source,
                                         const Eigen::Isometry3d& sensor_pose, ScanMatch* m) {
  const Eigen::Matrix3d vehicle_in_map = (sensor_pose * sensor_in_body_.inverse()).linear();
  const GeometricDegeneracy d = geometricDegeneracy(window_->finestMap(), source, sensor_pose,
                                                    vehicle_in_map, params_.geometric_degeneracy);
  m->detail += (m->detail.empty() ? "" : "; ") + describe(d);
  if (d.degenerate_directions == 0) return;
  ++scans_geometrically_degenerate_;
  m->registration_covariance = inflatedAlongDegenerateDirections(
      m->registration_covariance, d, params_.geometric_degeneracy.degenerate_std_m);
}

mrpt::containers::yaml NdtMatcher::defaultParams() const {
  return paramsToYaml(NdtMatcherParams{});
}

}  // namespace ins_ndt_fdie
