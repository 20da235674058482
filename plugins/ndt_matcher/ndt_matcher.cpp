/** @brief NdtMatcher plugin implementation: the per-scan pipeline of paper §2.3. */
#include "ndt_matcher.h"

#include <ins_ndt_fdie/log_throttle.h>
#include <ins_ndt_fdie/stopwatch.h>
#include <ins_ndt_fdie/config.h>

#include "voxel_filter.h"

#include <time.h>

#include <chrono>
#include <filesystem>
#include <future>

namespace ins_ndt_fdie {

IMPLEMENTS_MRPT_OBJECT(NdtMatcher, PluginBase, ins_ndt_fdie)

namespace {

/** Process CPU time [ms]: unlike wall time, barely affected by other jobs on the machine. */
double cpuMilliseconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

/**
 * The non-ground points of `points` followed by its ground points (flags in `ground`)
 * filtered again at `ground_leaf_m`; `ground` is replaced by the flags of the result.
 */
PointCloudXYZ filterByClass(const PointCloudXYZ& points, double ground_leaf_m,
                            std::vector<uint8_t>* ground) {
  PointCloudXYZ result, ground_points;
  result.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    ((*ground)[i] ? ground_points : result).push_back(points[i]);
  }
  const size_t non_ground = result.size();
  const PointCloudXYZ thinned = voxelDownsample(ground_points, ground_leaf_m);
  result.insert(result.end(), thinned.begin(), thinned.end());
  ground->assign(result.size(), 1);
  std::fill(ground->begin(), ground->begin() + non_ground, 0);
  return result;
}

const char* kCsvHeader =
    "time_s,matched,converged,reason,used_idm,selection_reason,cluster_count,along_track_share,"
    "score,nvtl,overlap_ratio,min_hessian_eigenvalue,iterations,points_in,points_used,"
    "x_m,y_m,z_m,prior_x_m,prior_y_m,prior_z_m,std_x_m,std_y_m,std_z_m,deskew_ms,roi_ms,"
    "voxel_ms,selection_ms,match_ms,window_update_ms,total_ms,total_cpu_ms,"
    "qw,qx,qy,qz,prior_qw,prior_qx,prior_qy,prior_qz,std_rx_deg,std_ry_deg,std_rz_deg,"
    "transformation_probability,matched_points,subset_iterations,overlap_iterations,"
    "degenerate_directions,detail";

/** `text` as one CSV field: quoted, inner quotes doubled. */
std::string csvQuoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

void NdtMatcher::initialize(const mrpt::containers::yaml& params, const PipelineContext& context) {
  params_ = loadParams<NdtMatcherParams>(params, name() + ".params");
  for (const std::string& problem : {params_.preprocessing.check(), params_.matcher.check()})
    if (!problem.empty()) throw ConfigError(name() + ".params: " + problem);
  sensor_in_body_ = mountingTransform(params_.lever_arm_body_to_lidar_m,
                                      params_.boresight_body_to_lidar_rpy_deg);
  if (const auto from_tf = lookupStaticTransform(context.static_transforms, params_.base_frame,
                                                 params_.lidar_frame);
      from_tf && !params_.lidar_frame.empty()) {
    sensor_in_body_ = *from_tf;
    logFmt(mrpt::system::LVL_INFO, "LiDAR mounting from the data's %s <- %s transform",
           params_.base_frame.c_str(), params_.lidar_frame.c_str());
  }
  if (params_.mapping_fdi && params_.prior != "nav_state")
    throw ConfigError(name() + ".params.mapping_fdi: needs prior nav_state (the FDI compares "
                      "the NDT pose's change with the prior's)");
  fdi_ = fdie::MappingFdi(params_.fdi);
  window_ = std::make_unique<SlidingWindowNdt>(params_.matcher);
  if (params_.write_per_scan_csv && !context.output_dir.empty()) {
    std::filesystem::create_directories(context.output_dir);
    const auto path = std::filesystem::path(context.output_dir) /
                      ("ndt_scans_" + params_.solution_name + ".csv");
    csv_ = std::make_unique<std::ofstream>(path);
    if (!*csv_) throw std::runtime_error("cannot write " + path.string());
    *csv_ << kCsvHeader << "\n";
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
    const bool covered = params_.prior == "constant_velocity" ||
                         nav_states_.newest() >= sweepEnd(scan) ||
                         nav_states_.newest() >= scan.t + params_.max_scan_wait_s;
    if (!covered && !flush) return;
    processScan(scan);
    pending_.pop_front();
  }
}

std::optional<Eigen::Isometry3d> NdtMatcher::priorBodyPose(Time t) const {
  if (params_.prior == "nav_state") return nav_states_.at(t);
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

void NdtMatcher::processScan(const LidarScan& scan) {
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = cpuMilliseconds();
  ScanMatch m;
  m.t = scan.t;
  m.points_in = static_cast<int>(scan.points.size());
  std::optional<Eigen::Isometry3d> prior = priorBodyPose(scan.t);
  if (!prior && params_.prior == "constant_velocity" && registered_.empty())
    prior = Eigen::Isometry3d::Identity();  // odometry starts at the map origin
  if (!prior) {
    if (isPowerOfTen(++scans_without_prior_))
      logFmt(mrpt::system::LVL_WARN, "scan at %.3f skipped: no prior pose (%zu so far)", scan.t,
             scans_without_prior_);
    return;
  }
  m.prior_body_in_map = *prior;
  if (window_->scanCount() == 0 && !priorSettled()) {
    ++scans_prior_uncertain_;
    m.reason = "prior_uncertain";
    m.body_in_map = *prior;
    m.total_ms = millisecondsSince(start);
    publish(m);
    return;
  }
  // 1. deskew, 2. region of interest, 3. voxel filter
  PointCloudXYZ points = preprocess(scan, &m);  // while the last scan enters the window
  m.points_used = static_cast<int>(points.size());
  // 4. select pure / IDM NDT, 5. align to the window
  Eigen::Isometry3d sensor_pose = alignOrRestart(points, *prior, &m);
  // 6. mapping FDI: the height and roll the scan enters the window at
  m.body_in_map = sensor_pose * sensor_in_body_.inverse();
  if (params_.mapping_fdi) {
    m.body_in_map = applyMappingFdi(m.body_in_map, *prior, &m);
    sensor_pose = m.body_in_map * sensor_in_body_;
  }
  // 7. update the window with the scan at its (registered, corrected, guessed or prior) pose,
  // in the background until the next scan needs it, 8. publish
  const auto update_start = std::chrono::steady_clock::now();
  if (!points.empty()) window_->addScanInBackground(std::move(points), sensor_pose);
  m.window_update_ms += millisecondsSince(update_start);
  m.window_id = window_id_;
  trackWindow(m);
  setPoseCovariance(&m);
  registered_.add(scan.t, m.body_in_map);
  last_prior_and_registered_ = std::make_pair(*prior, m.body_in_map);
  m.total_ms = millisecondsSince(start);
  m.total_cpu_ms = cpuMilliseconds() - cpu_start;
  publish(m);
}

namespace {
const char* branchName(fdie::FdiBranch branch) {
  switch (branch) {
    case fdie::FdiBranch::kKept:
      return "kept";
    case fdie::FdiBranch::kReplacedByPrior:
      return "prior";
    case fdie::FdiBranch::kAveraged:
      return "average";
    case fdie::FdiBranch::kRejected:
      return "rejected";
  }
  return "none";
}
}  // namespace

Eigen::Isometry3d NdtMatcher::applyMappingFdi(const Eigen::Isometry3d& registered_body,
                                              const Eigen::Isometry3d& prior_body, ScanMatch* m) {
  if (!m->converged) {  // the scan enters at its guess: the next reference, nothing decided
    fdi_.commit(m->t, registered_body, prior_body);
    return registered_body;
  }
  fdie::MappingFdiInput input;
  input.t = m->t;
  input.ndt_body_in_map = registered_body;
  input.prior_body_in_map = prior_body;
  input.prior_covariance = prior_pose_covariance_;
  const fdie::MappingFdiResult r = fdi_.update(input);
  m->fdi_height_branch = branchName(r.height.branch);
  m->fdi_roll_branch = branchName(r.roll.branch);
  ++fdi_counts_["height." + m->fdi_height_branch];
  ++fdi_counts_["roll." + m->fdi_roll_branch];
  if (!r.valid) {
    if (isPowerOfTen(fdi_counts_["rejected_input"]++ + 1))
      logFmt(mrpt::system::LVL_WARN, "scan at %.3f: mapping FDI rejected its input (%s)", m->t,
             r.reason.c_str());
    return registered_body;
  }
  if (r.corrected()) m->detail += (m->detail.empty() ? "" : "; ") + std::string("fdi: ") +
                                  r.height.detail + " | " + r.roll.detail;
  return r.corrected_body_in_map;
}

void NdtMatcher::trackWindow(const ScanMatch& m) {
  const Eigen::Vector3d position = m.body_in_map.translation();
  if (last_window_position_) distance_since_anchor_m_ += (position - *last_window_position_).norm();
  last_window_position_ = position;
}

void NdtMatcher::setPoseCovariance(ScanMatch* m) {
  if (!m->converged) return;  // the identity: no measurement (the FDE tests converged first)
  const NdtCovarianceOutcome c = calibratedNdtCovariance(
      m->registration_covariance, distance_since_anchor_m_, params_.pose_covariance);
  if (!c.valid && isPowerOfTen(++covariance_invalid_))
    logFmt(mrpt::system::LVL_WARN,
           "scan at %.3f: registration covariance not finite/PD, every direction degenerate "
           "(%zu so far)", m->t, covariance_invalid_);
  m->covariance = c.covariance;
}

Eigen::Isometry3d NdtMatcher::alignOrRestart(const PointCloudXYZ& points,
                                             const Eigen::Isometry3d& prior_body, ScanMatch* m) {
  const Eigen::Isometry3d sensor_prior = sensorInMap(prior_body, sensor_in_body_);
  if (window_->scanCount() == 0) {
    m->reason = "first_scan";
    return sensor_prior;
  }
  m->window_update_ms = window_->waitForUpdate();  // the last scan's update, if still running
  // A propagated guess keeps the prior along the directions the scan leaves unobserved.
  const bool propagated = params_.prior == "nav_state" && params_.initial_guess == "propagated";
  const Eigen::Isometry3d sensor_pose =
      registerScan(points, sensorInMap(initialGuess(prior_body), sensor_in_body_),
                   propagated ? &sensor_prior : nullptr, m);
  const double deviation_m = (sensor_pose.translation() - sensor_prior.translation()).norm();
  if (params_.prior != "nav_state" || deviation_m <= params_.restart_deviation_m)
    return sensor_pose;
  ++scans_restarted_;
  logFmt(mrpt::system::LVL_WARN, "scan at %.3f: %.2f m from the prior, window restarted", m->t,
         deviation_m);
  window_->clear();
  ++window_id_;
  distance_since_anchor_m_ = 0.0;
  last_window_position_.reset();
  fdi_.reset();
  m->converged = false;
  m->reason = "far_from_prior";
  return sensor_prior;
}

Eigen::Isometry3d NdtMatcher::initialGuess(const Eigen::Isometry3d& prior_body) const {
  if (params_.prior != "nav_state" || params_.initial_guess != "propagated" ||
      !last_prior_and_registered_) {
    return prior_body;
  }
  const auto& [last_prior, last_registered] = *last_prior_and_registered_;
  return last_registered * last_prior.inverse() * prior_body;
}

bool NdtMatcher::priorSettled() const {
  if (params_.prior != "nav_state") return true;
  const auto within = [](double std, double limit) { return limit <= 0.0 || std < 0.0 || std <= limit; };
  return within(prior_position_std_m_, params_.start_max_prior_std_m) &&
         within(prior_attitude_std_deg_, params_.start_max_prior_attitude_std_deg);
}

PointCloudXYZ NdtMatcher::preprocess(const LidarScan& scan, ScanMatch* m) {
  auto start = std::chrono::steady_clock::now();
  DeskewOutcome deskewed;
  if (params_.preprocessing.deskew) {
    deskewed = deskewScan(scan, sensorPoseAt());
    if (!deskewed.deskewed) ++scans_not_deskewed_;
  } else {
    deskewed.points = scanPoints(scan);
  }
  m->deskew_ms = millisecondsSince(start);
  start = std::chrono::steady_clock::now();
  PointCloudXYZ roi = extractRegionOfInterest(deskewed.points, params_.preprocessing);
  m->roi_ms = millisecondsSince(start);
  start = std::chrono::steady_clock::now();
  const double leaf = params_.preprocessing.voxel_leaf_m;
  if (leaf > 0.0) roi = voxelDownsample(roi, leaf);
  m->voxel_ms = millisecondsSince(start);
  return roi;
}

PointCloudXYZ NdtMatcher::vehicleFrame(const PointCloudXYZ& points_sensor) const {
  PointCloudXYZ vehicle(points_sensor.size());
  const Eigen::Isometry3f to_body = sensor_in_body_.cast<float>();
  for (size_t i = 0; i < points_sensor.size(); ++i) vehicle[i] = to_body * points_sensor[i];
  return vehicle;
}

Eigen::Isometry3d NdtMatcher::registerScan(const PointCloudXYZ& points,
                                           const Eigen::Isometry3d& sensor_guess,
                                           const Eigen::Isometry3d* unobserved_from,
                                           ScanMatch* m) {
  const auto start = std::chrono::steady_clock::now();
  bool use_idm = params_.selection == "idm";
  m->selection_reason = "selection: " + params_.selection;
  // The map keeps every voxel_leaf_m point; registration may use a sparser source, its
  // height-only ground points sparser still. A sparser source is classified on its own points:
  // a filter per class of the dense points gave mixed voxels (a wall's foot) two centroids,
  // and a p90 scan-to-scan error of 11 cm instead of 2 cm on the simulated loop's first 100 s.
  // Then the selection rule's analysis of the dense points runs beside it, on another core.
  const double leaf = params_.preprocessing.voxel_leaf_m;
  const double source_leaf = std::max(params_.preprocessing.source_voxel_leaf_m, leaf);
  const bool sparser_source = source_leaf > leaf;
  std::future<ScanAnalysis> analysis;
  if (params_.selection == "auto") {
    analysis = std::async(sparser_source ? std::launch::async : std::launch::deferred,
                          [&] { return analyzeScan(vehicleFrame(points), params_.selection_rule); });
  }
  std::vector<uint8_t> ground;
  PointCloudXYZ sparser;
  if (sparser_source) {
    sparser = voxelDownsample(points, source_leaf);
    if (params_.ground_height_only) ground = groundMask(vehicleFrame(sparser), params_.selection_rule);
  }
  if (analysis.valid()) {
    ScanAnalysis a = analysis.get();
    use_idm = a.use_idm;
    m->selection_reason = a.reason;
    m->cluster_count = a.cluster_count;
    m->along_track_share = a.along_track_share;
    if (!sparser_source && params_.ground_height_only) ground.swap(a.ground);
  } else if (!sparser_source && params_.ground_height_only) {
    ground = groundMask(vehicleFrame(points), params_.selection_rule);
  }
  const PointCloudXYZ* source = sparser_source ? &sparser : &points;
  const double ground_leaf = std::max(params_.preprocessing.source_ground_voxel_leaf_m, source_leaf);
  PointCloudXYZ thinned;
  if (!ground.empty() && ground_leaf > source_leaf) {
    thinned = filterByClass(*source, ground_leaf, &ground);
    source = &thinned;
  }
  m->points_used = static_cast<int>(source->size());
  m->selection_ms = millisecondsSince(start);
  const NdtResult r = window_->align(*source, sensor_guess, use_idm, ground, unobserved_from);
  m->matched = true;
  m->used_idm = use_idm;
  m->converged = r.converged;
  m->reason = r.reason;
  m->detail = r.detail;
  m->score = r.score, m->nvtl = r.nvtl, m->overlap_ratio = r.overlap_ratio;
  m->transformation_probability = r.transformation_probability;
  m->min_hessian_eigenvalue = r.hessian_eigenvalues[0];
  m->matched_points = r.matched_points;
  m->iterations = r.iterations;
  m->subset_iterations = r.subset_iterations;
  m->overlap_iterations = r.overlap_iterations;
  m->degenerate_directions = r.degenerate_directions;
  m->match_ms = r.time_ms;
  if (!r.converged) return sensor_guess;
  m->registration_covariance = r.covariance;
  return r.pose;
}

void NdtMatcher::publish(const ScanMatch& m) {
  scans_matched_ += m.matched;
  scans_converged_ += m.converged;
  scans_idm_ += m.used_idm;
  last_total_ms_ = m.total_ms;
  last_reason_ = m.reason;
  writeCsvRow(m);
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

void NdtMatcher::writeCsvRow(const ScanMatch& m) {
  if (!csv_) return;
  const Eigen::Vector3d p = m.body_in_map.translation(), q = m.prior_body_in_map.translation();
  const Eigen::Vector3d sd = m.covariance.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
  const Eigen::Vector3d sd_deg =
      m.covariance.diagonal().tail<3>().cwiseMax(0.0).cwiseSqrt() * (180.0 / M_PI);
  const Eigen::Quaterniond a(m.body_in_map.linear()), b(m.prior_body_in_map.linear());
  char line[1024];
  std::snprintf(line, sizeof(line),
                "%.4f,%d,%d,%s,%d,\"%s\",%d,%.4f,%.3f,%.5f,%.4f,%.4g,%d,%d,%d,%.4f,%.4f,%.4f,"
                "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,"
                "%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,%.4f,%.4f,%.4f,%.5f,%d,%d,%d,%d,",
                m.t, m.matched, m.converged, m.reason.c_str(), m.used_idm,
                m.selection_reason.c_str(), m.cluster_count, m.along_track_share, m.score, m.nvtl,
                m.overlap_ratio, m.min_hessian_eigenvalue, m.iterations, m.points_in,
                m.points_used, p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), sd.x(), sd.y(), sd.z(),
                m.deskew_ms, m.roi_ms, m.voxel_ms, m.selection_ms, m.match_ms,
                m.window_update_ms, m.total_ms, m.total_cpu_ms, a.w(), a.x(), a.y(), a.z(),
                b.w(), b.x(), b.y(), b.z(), sd_deg.x(), sd_deg.y(), sd_deg.z(),
                m.transformation_probability, m.matched_points, m.subset_iterations,
                m.overlap_iterations, m.degenerate_directions);
  *csv_ << line << csvQuoted(m.detail) << "\n";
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

mrpt::containers::yaml NdtMatcher::defaultParams() const { return paramsToYaml(NdtMatcherParams{}); }

}  // namespace ins_ndt_fdie
