/** @brief DynamicMap plugin: scans georeferenced at the followed solution into the local and drive
 * maps. */
#include "dynamic_map.h"

#include <ins_ndt_fdie/log_throttle.h>
#include <ins_ndt_fdie/stopwatch.h>
#include <ins_ndt_fdie/config.h>

#include "scan_preprocessing.h"
#include "voxel_filter.h"

#include <time.h>

#include <chrono>
#include <cmath>
#include <filesystem>

namespace ins_ndt_fdie {

IMPLEMENTS_MRPT_OBJECT(DynamicMap, PluginBase, ins_ndt_fdie)

namespace {

/** CPU time of the calling thread [ms]: barely affected by other jobs on the machine. */
double threadCpuMilliseconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

}  // namespace

void DynamicMap::initialize(const mrpt::containers::yaml& params, const PipelineContext& context) {
  params_ = loadParams<DynamicMapParams>(params, name() + ".params");
  if (const std::string problem = params_.check(); !problem.empty())
    throw ConfigError(name() + ".params: " + problem);
  context_ = context;
  solution_ = params_.solution.empty() ? context.primary_solution : params_.solution;
  sensor_in_body_ =
      mountingTransform(params_.lever_arm_body_to_lidar_m, params_.boresight_body_to_lidar_rpy_deg);
  if (const auto from_tf =
          lookupStaticTransform(context.static_transforms, params_.base_frame, params_.lidar_frame);
      from_tf && !params_.lidar_frame.empty()) {
    sensor_in_body_ = *from_tf;
  }
  OccupancyModel local_model = params_.local_map.map.model();
  local_model.decay_log_odds_per_s = static_cast<float>(params_.local_map.decay_log_odds_per_s);
  local_ = std::make_unique<OccupancyGrid>(params_.local_map.map.resolution_m, local_model,
                                           params_.local_map.max_scans > 0);
  drive_ = std::make_unique<OccupancyGrid>(params_.drive_map.map.resolution_m,
                                           params_.drive_map.map.model());
}

void DynamicMap::onNavSolution(const NavSolutionEvent& e) {
  const NavSolution& s = e.solution;
  if (solution_.empty()) solution_ = s.solution;  // no primary named: the first solution
  const bool local = s.solution == solution_;
  const bool drive =
      !params_.drive_map.solution.empty() && s.solution == params_.drive_map.solution;
  if (!local && !drive) return;
  if (!s.has_attitude) {  // a position-only solution cannot orient a scan
    if (isPowerOfTen(++epochs_not_finite_))
      logFmt(mrpt::system::LVL_WARN, "%s has no attitude: epochs ignored", s.solution.c_str());
    return;
  }
  Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
  body.linear() = s.state.attitude.normalized().toRotationMatrix();
  body.translation() = s.state.position_enu_m;
  const bool finite = std::isfinite(s.state.t) && body.matrix().allFinite();
  if (!finite && isPowerOfTen(++epochs_not_finite_))
    logFmt(mrpt::system::LVL_WARN, "%s epoch at %.3f not finite: ignored (%zu so far)",
           s.solution.c_str(), s.state.t, epochs_not_finite_);
  if (!finite) return;
  if (local) track_.add(s.state.t, body);
  if (local && !params_.drive_map.solution.empty()) local_history_.add(s.state.t, body);
  if (drive && !local) drive_track_.add(s.state.t, body);
  if (local) processReadyScans(false);
}

void DynamicMap::onLidarScan(const LidarScanEvent& e) {
  ++scans_in_;
  if (!e.scan || e.scan->points.empty() || !std::isfinite(e.scan->t)) {
    if (isPowerOfTen(++scans_empty_))
      logFmt(mrpt::system::LVL_WARN, "empty scan (or without a finite stamp) skipped (%zu so far)",
             scans_empty_);
    return;
  }
  pending_.push_back(e.scan);
  if (pending_.size() > static_cast<size_t>(params_.max_pending_scans)) {
    pending_.pop_front();
    if (isPowerOfTen(++scans_dropped_waiting_))
      logFmt(mrpt::system::LVL_WARN, "too many scans waiting for poses: dropped the oldest");
  }
  processReadyScans(false);
}

void DynamicMap::onEndOfData(const EndOfDataEvent&) {
  processReadyScans(true);
  if (!context_.output_dir.empty()) {
    const std::string dir = (std::filesystem::path(context_.output_dir) / "maps").string();
    try {
      last_export_paths_ = saveMaps(dir);
      logFmt(mrpt::system::LVL_INFO, "maps written to %s", dir.c_str());
    } catch (const std::exception& error) {
      ++export_failures_;
      last_export_error_ = error.what();
      logFmt(mrpt::system::LVL_ERROR, "maps not written: %s (they stay in memory)", error.what());
    }
  }
}

void DynamicMap::processReadyScans(bool flush) {
  while (!pending_.empty()) {
    const LidarScan& scan = *pending_.front();
    const bool covered =
        track_.newest() >= sweepEnd(scan) || track_.newest() >= scan.t + params_.max_scan_wait_s;
    if (!covered && !flush) return;
    processScan(scan);
    pending_.pop_front();
  }
}

std::vector<Eigen::Vector3f> DynamicMap::preparePoints(const LidarScan& scan) {
  size_t finite = 0;
  for (const LidarPoint& p : scan.points)
    finite += std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  points_not_finite_ += scan.points.size() - finite;
  DeskewOutcome deskewed;
  if (params_.deskew) {
    deskewed = deskewScan(scan, [this](Time t) -> std::optional<Eigen::Isometry3d> {
      const auto body = track_.at(t, params_.max_pose_gap_s);
      if (!body) return std::nullopt;
      return sensorInMap(*body, sensor_in_body_);
    });
    if (!deskewed.deskewed) ++scans_not_deskewed_;
  } else {
    deskewed.points = scanPoints(scan);
  }
  ScanPreprocessingParams crop;
  crop.min_range_m = params_.min_range_m;
  crop.max_range_m = params_.max_range_m;
  crop.body_box_min_m = params_.body_box_min_m;
  crop.body_box_max_m = params_.body_box_max_m;
  crop.min_z_m = -params_.max_range_m - 1.0;  // the range band bounds the height
  crop.max_z_m = params_.max_range_m + 1.0;
  std::vector<Eigen::Vector3f> kept = extractRegionOfInterest(deskewed.points, crop);
  points_outside_ += finite - std::min(finite, kept.size());
  return kept;
}

void DynamicMap::processScan(const LidarScan& scan) {
  MapUpdateTiming timing;
  timing.t = scan.t;
  const auto start = std::chrono::steady_clock::now();
  const std::optional<Eigen::Isometry3d> body = track_.at(scan.t, params_.max_pose_gap_s);
  if (!body) {
    if (isPowerOfTen(++scans_not_accepted_))
      logFmt(mrpt::system::LVL_INFO, "scan at %.3f: no accepted %s pose, not inserted (%zu so far)",
             scan.t, solution_.c_str(), scans_not_accepted_);
    return;
  }
  const std::vector<Eigen::Vector3f> points = preparePoints(scan);
  if (points.empty()) {
    ++scans_empty_;
    return;
  }
  const Eigen::Isometry3d sensor = sensorInMap(*body, sensor_in_body_);
  timing.prepare_ms = millisecondsSince(start);
  timing.points = points.size();
  insertIntoLocalMap(points, sensor, scan.t, timing);
  if (params_.drive_map.enabled) {
    if (params_.drive_map.solution.empty() || params_.drive_map.solution == solution_) {
      insertIntoDriveMap(points, sensor, scan.t);
    } else {
      held_.push_back({scan.t, *body, voxelDownsample(points, params_.drive_map.map.resolution_m)});
    }
  }
  ++scans_inserted_;
  newest_scan_t_ = scan.t;
  timings_.push_back(timing);
  publishEvent(
      RegisteredScanEvent(scan.t, solution_, params_.frame_id, *body, newest_scan_in_map_));
}

void DynamicMap::insertIntoLocalMap(const std::vector<Eigen::Vector3f>& points_sensor,
                                    const Eigen::Isometry3d& sensor_in_map, Time t,
                                    MapUpdateTiming& timing) {
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = threadCpuMilliseconds();
  std::vector<Eigen::Vector3f> endpoints(points_sensor.size());
  const Eigen::Isometry3f to_map = sensor_in_map.cast<float>();
  for (size_t i = 0; i < points_sensor.size(); ++i) endpoints[i] = to_map * points_sensor[i];
  const ScanInsertStats stats = local_->insertScan(sensor_in_map.translation(), endpoints, t,
                                                   params_.local_map.map.stop_after_cleared_cells);
  newest_scan_in_map_ = std::make_shared<const std::vector<Eigen::Vector3f>>(std::move(endpoints));
  timing.free_updates = stats.free_updates;
  timing.local_ms = millisecondsSince(start);
  timing.local_cpu_ms = threadCpuMilliseconds() - cpu_start;
  local_scan_times_.push_back(t);
  const size_t kept = std::max<size_t>(1, params_.local_map.max_scans);
  while (local_scan_times_.size() > kept) local_scan_times_.pop_front();
  if (t - last_forget_t_ >= params_.local_map.forget_interval_s) {
    const auto forget_start = std::chrono::steady_clock::now();
    local_->forgetBeyond(sensor_in_map.translation().head<2>(), params_.local_map.radius_m);
    const size_t window = static_cast<size_t>(params_.local_map.max_scans);
    if (window > 0 && local_scan_times_.size() >= window)
      local_->forgetNotObservedSince(local_scan_times_[local_scan_times_.size() - window]);
    local_->forgetDecayed(t);
    last_forget_t_ = t;
    timing.forget_ms = millisecondsSince(forget_start);
  }
  timing.local_bytes = local_->memoryBytes();
  timing.local_cells = local_->knownCells();
  peak_local_bytes_ = std::max(peak_local_bytes_, timing.local_bytes);
}

void DynamicMap::insertIntoDriveMap(const std::vector<Eigen::Vector3f>& points_sensor,
                                    const Eigen::Isometry3d& sensor_in_map, Time t) {
  std::vector<Eigen::Vector3f> endpoints(points_sensor.size());
  const Eigen::Isometry3f to_map = sensor_in_map.cast<float>();
  for (size_t i = 0; i < points_sensor.size(); ++i) endpoints[i] = to_map * points_sensor[i];
  drive_->insertScan(sensor_in_map.translation(), endpoints, t,
                     params_.drive_map.map.stop_after_cleared_cells);
  drive_sensor_poses_.emplace_back(t, sensor_in_map);
}

mrpt::containers::yaml DynamicMap::defaultParams() const {
  return paramsToYaml(DynamicMapParams{});
}

}  // namespace ins_ndt_fdie
