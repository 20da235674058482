/** @brief NdtMatcher per-scan pipeline: prior, deskew, ROI, voxel, select, align, FDI, window. */
#include "ndt_matcher.h"

#include <ins_ndt_fdie/log_throttle.h>
#include <ins_ndt_fdie/stopwatch.h>

#include "voxel_filter.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <future>

namespace ins_ndt_fdie {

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

}  // namespace

void NdtMatcher::processScan(const LidarScan& scan) {
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = cpuMilliseconds();
  ScanMatch m;
  m.t = scan.t;
  m.points_in = static_cast<int>(scan.points.size());
  std::optional<Eigen::Isometry3d> prior = priorBodyPose(scan.t);
  if (!prior && prior_mode_ == PriorMode::kConstantVelocity && registered_.empty())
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
  if (r.corrected())
    m->detail += (m->detail.empty() ? "" : "; ") + std::string("fdi: ") + r.height.detail + " | " +
                 r.roll.detail;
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
           "(%zu so far)",
           m->t, covariance_invalid_);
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
  const bool propagated =
      prior_mode_ == PriorMode::kNavState && initial_guess_ == InitialGuess::kPropagated;
  const Eigen::Isometry3d sensor_pose =
      registerScan(points, sensorInMap(initialGuess(prior_body), sensor_in_body_),
                   propagated ? &sensor_prior : nullptr, m);
  const double deviation_m = (sensor_pose.translation() - sensor_prior.translation()).norm();
  if (prior_mode_ != PriorMode::kNavState || deviation_m <= params_.restart_deviation_m)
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
  if (prior_mode_ != PriorMode::kNavState || initial_guess_ != InitialGuess::kPropagated ||
      !last_prior_and_registered_) {
    return prior_body;
  }
  const auto& [last_prior, last_registered] = *last_prior_and_registered_;
  return last_registered * last_prior.inverse() * prior_body;
}

bool NdtMatcher::priorSettled() const {
  if (prior_mode_ != PriorMode::kNavState) return true;
  const auto within = [](double std, double limit) {
    return limit <= 0.0 || std < 0.0 || std <= limit;
  };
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
                                           const Eigen::Isometry3d* unobserved_from, ScanMatch* m) {
  const auto start = std::chrono::steady_clock::now();
  bool use_idm = selection_ == Selection::kIdm;
  m->selection_reason = "selection: " + params_.selection;
  // The map keeps every voxel_leaf_m point; registration may use a sparser source, its
  // height-only ground points sparser still. A sparser source is classified on its own points:
  // a filter per class of the dense points would give mixed voxels (a wall's foot) two
  // centroids, one of them a height-only point. The selection rule's analysis of the dense
  // points runs beside it, on another core.
  const double leaf = params_.preprocessing.voxel_leaf_m;
  const double source_leaf = std::max(params_.preprocessing.source_voxel_leaf_m, leaf);
  const bool sparser_source = source_leaf > leaf;
  std::future<ScanAnalysis> analysis;
  if (selection_ == Selection::kAuto) {
    analysis = std::async(sparser_source ? std::launch::async : std::launch::deferred, [&] {
      return analyzeScan(vehicleFrame(points), params_.selection_rule);
    });
  }
  std::vector<uint8_t> ground;
  PointCloudXYZ sparser;
  if (sparser_source) {
    sparser = voxelDownsample(points, source_leaf);
    if (params_.ground_height_only)
      ground = groundMask(vehicleFrame(sparser), params_.selection_rule);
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
  const double ground_leaf =
      std::max(params_.preprocessing.source_ground_voxel_leaf_m, source_leaf);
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
  if (params_.geometric_degeneracy.enabled) flagGeometricDegeneracy(*source, r.pose, m);
  return r.pose;
}

}  // namespace ins_ndt_fdie
