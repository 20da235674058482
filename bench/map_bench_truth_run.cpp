/** @brief `ins_ndt_fdie bench map`, part 1 and the shared pieces (map_bench_truth_run.h). */
#include "map_bench_truth_run.h"

#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/plugin_loader.h>

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace ins_ndt_fdie::map_bench {
namespace {

/** The direction of the injected pose offsets: horizontal, 30 deg from east, so that it is
 *  aligned with neither axis of the grid (an offset of a whole cell along an axis would shift
 *  the axis-aligned walls onto the next cells exactly). */
const Eigen::Vector3d kOffsetDirection(0.8660254037844386, 0.5, 0.0);

/** CPU time of this thread [ms]: both contestants run on it, one core each. */
double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

/** Wall time [ms] (monotonic). */
double wallMs() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

std::shared_ptr<DynamicMap> createMap(const mrpt::containers::yaml& params,
                                      const PipelineContext& context) {
  auto map = std::dynamic_pointer_cast<DynamicMap>(
      createPlugin("ins_ndt_fdie::DynamicMap", "libins_ndt_fdie_dynamic_map.so"));
  map->initialize(params, context);
  return map;
}

/** The truth pose at t, its position shifted by `offset_m` (ENU). */
NavSolutionEvent truthEpoch(const sim::Route& route, double t,
                            const Eigen::Vector3d& offset_m = Eigen::Vector3d::Zero()) {
  const sim::VehicleState state = route.stateAt(t);
  NavSolution s;
  s.solution = "truth";
  s.state.t = t;
  s.state.position_enu_m = state.position_enu_m + offset_m;
  s.state.attitude = state.attitude;
  s.has_attitude = true;
  return NavSolutionEvent(s);
}

double decileMedian(const std::vector<double>& v, bool last) {
  if (v.empty()) return 0.0;
  const size_t n = std::max<size_t>(1, v.size() / 10);
  return last ? quantilesOf({v.end() - n, v.end()}).median
              : quantilesOf({v.begin(), v.begin() + n}).median;
}

}  // namespace

mrpt::containers::yaml mapParams(const Options& o, const std::string& solution,
                                 const std::string& drive_solution) {
  std::ostringstream s;
  s << "solution: " << solution << "\nmax_range_m: " << o.range_m
    << "\nlocal_map: {map: {resolution_m: " << o.resolution_m << "}}\n"
    << "drive_map: {solution: '" << drive_solution << "', map: {resolution_m: " << o.resolution_m
    << "}}\n";
  const auto params = mrpt::containers::yaml::FromText(s.str());
  if (o.extra_params.empty()) return params;
  return mergeYamlMaps(params, mrpt::containers::yaml::FromText(o.extra_params));
}

QualityRow qualityRow(const std::string& name, DynamicMap& map, const TruthCells& truth,
                      const std::vector<uint64_t>& dynamic_cells, const sim::Simulation& sim,
                      double stamp_offset_s) {
  QualityRow row;
  row.solution = name;
  map.driveMap();  // the held scans go in first (their poses too)
  std::vector<double> errors;
  for (const auto& [t, sensor] : map.driveSensorPoses()) {
    const Eigen::Isometry3d truth_sensor =
        sim.route().poseAt(t - stamp_offset_s) * sim.lidar().bodyToLidar();
    errors.push_back((sensor.translation() - truth_sensor.translation()).norm());
  }
  row.sensor_position_error_m = quantilesOf(errors);
  const double t_end = map.newestScanTime();
  row.score = scoreAgainstTruth(map.driveMap(), t_end, truth.on_faces);
  row.score_floor_keyed = scoreAgainstTruth(map.driveMap(), t_end, truth.cells);
  row.score_within_1 = scoreAgainstTruth(map.driveMap(), t_end, truth.cells, 1);
  row.drive_ghost_share =
      occupiedShare(map.driveMap(), t_end, dynamic_cells, truth.cells, &row.drive_ghost_cells);
  row.scans_inserted = std::stoul(map.health().values.at("scans_inserted"));
  row.drive_scans_at_fallback_pose =
      std::stoul(map.health().values.at("drive_scans_at_fallback_pose"));
  row.scans_not_accepted = std::stoul(map.health().values.at("scans_not_accepted"));
  return row;
}

TruthRun::TruthRun(const sim::Simulation& simulation, const Options& o, const TruthCells& truth)
    : simulation_(simulation), o_(o), truth_(truth), baseline_(o.resolution_m) {
  PipelineContext context;
  context.static_transforms.push_back({"base_link", "velodyne", simulation.lidar().bodyToLidar()});
  map_ = createMap(mapParams(o, "truth", ""), context);
  map_->observeBegin(feeder_);
  for (const double offset_m : o.truth_offsets_m) {
    offset_maps_.push_back(
        {offset_m, createMap(mapParams(o, "truth", ""), context), std::make_unique<Feeder>()});
    offset_maps_.back().map->observeBegin(*offset_maps_.back().feeder);
  }
}

void TruthRun::scan(size_t k) {
  const sim::SimulatedSweep sweep = simulation_.sweep(k);
  const double t0 = sweep.scan.t, period = simulation_.lidar().sweepPeriod();
  const LidarScanEvent scan_event(std::make_shared<LidarScan>(sweep.scan));
  for (; next_epoch_t_ <= t0 + period + 1e-9; next_epoch_t_ += 0.01) {
    feeder_.send(truthEpoch(simulation_.route(), next_epoch_t_));
    for (const OffsetMap& m : offset_maps_)
      m.feeder->send(truthEpoch(simulation_.route(), next_epoch_t_, m.offset_m * kOffsetDirection));
  }
  for (const OffsetMap& m : offset_maps_) m.feeder->send(scan_event);
  const size_t inserted_before = map_->timings().size();
  feeder_.send(scan_event);  // deskewed by the plugin
  if (map_->timings().size() == inserted_before) return;
  const MapUpdateTiming& timing = map_->timings().back();
  local_ms_.push_back(timing.local_cpu_ms);
  local_wall_ms_.push_back(timing.local_ms);
  prepare_.push_back(timing.prepare_ms);
  if (timing.forget_ms > 0.0) forget_.push_back(timing.forget_ms);
  points_.push_back(double(timing.points));
  updates_.push_back(double(timing.free_updates));
  const Eigen::Isometry3d sensor =
      simulation_.route().poseAt(t0) * simulation_.lidar().bodyToLidar();
  octomap::Pointcloud cloud;
  trackMovingObjects(sweep, sensor, t0, &cloud);
  if (o_.baseline_every > 0 && k % o_.baseline_every == 0) {
    const double start = threadCpuMs(), wall_start = wallMs();
    const Eigen::Vector3d origin = sensor.translation();
    baseline_.insertPointCloud(cloud, octomap::point3d(origin.x(), origin.y(), origin.z()));
    baseline_ms_.push_back(threadCpuMs() - start);
    baseline_wall_ms_.push_back(wallMs() - wall_start);
    local_on_baseline_.push_back(timing.local_cpu_ms);
    local_wall_on_baseline_.push_back(timing.local_ms);
  }
}

void TruthRun::finish(MapBenchReport& report) {
  SpeedResult& s = report.speed;
  s.scans = local_ms_.size();
  s.baseline_every = o_.baseline_every;
  s.local_ms = quantilesOf(local_ms_);
  s.local_ms_baseline_scans = quantilesOf(local_on_baseline_);
  s.baseline_ms = quantilesOf(baseline_ms_);
  s.local_wall_ms = quantilesOf(local_wall_ms_);
  s.local_wall_ms_baseline_scans = quantilesOf(local_wall_on_baseline_);
  s.baseline_wall_ms = quantilesOf(baseline_wall_ms_);
  s.prepare_ms = quantilesOf(prepare_);
  s.forget_ms = quantilesOf(forget_);
  s.points_per_scan = quantilesOf(points_);
  s.free_updates_per_scan = quantilesOf(updates_);
  s.first_decile_median_ms = decileMedian(local_ms_, false);
  s.last_decile_median_ms = decileMedian(local_ms_, true);
  s.baseline_first_decile_ms = decileMedian(baseline_ms_, false);
  s.baseline_last_decile_ms = decileMedian(baseline_ms_, true);
  s.peak_local_map_mb = map_->peakLocalMapBytes() / 1e6;
  s.final_local_map_mb = map_->localMap().memoryBytes() / 1e6;
  s.baseline_tree_mb = baseline_.memoryUsage() / 1e6;
  const double export_start = threadCpuMs();
  const OctomapBytes bytes = map_->localMapBytes(true);
  s.local_export_ms = threadCpuMs() - export_start;
  report.local_ghost_share = ghosts_.share();
  report.local_ghost_checked = ghosts_.checked();
  std::sort(dynamic_cells_.begin(), dynamic_cells_.end());
  dynamic_cells_.erase(std::unique(dynamic_cells_.begin(), dynamic_cells_.end()),
                       dynamic_cells_.end());
  report.quality.push_back(qualityRow("truth", *map_, truth_, dynamic_cells_, simulation_, 0.0));
  for (const OffsetMap& m : offset_maps_) {
    char name[64];
    std::snprintf(name, sizeof(name), "truth + %.2f m offset", m.offset_m);
    report.quality.push_back(qualityRow(name, *m.map, truth_, dynamic_cells_, simulation_, 0.0));
  }
}

void TruthRun::trackMovingObjects(const sim::SimulatedSweep& sweep, const Eigen::Isometry3d& sensor,
                                  double t0, octomap::Pointcloud* cloud) {
  std::vector<octomap::OcTreeKey> moving;
  for (size_t i = 0; i < sweep.undistorted.points.size(); ++i) {
    const LidarPoint& p = sweep.undistorted.points[i];
    const Eigen::Vector3d local(p.x, p.y, p.z);
    const double range = local.norm();
    if (range < 1.5 || range > o_.range_m) continue;
    const Eigen::Vector3d world = sensor * local;
    cloud->push_back(float(world.x()), float(world.y()), float(world.z()));
    if (sweep.hit_ids[i] >= sim::RayCaster::kDynamicIdOffset)
      if (const auto key = map_->localMap().key(world)) moving.push_back(*key);
  }
  ghosts_.observe(moving, t0);
  ghosts_.check(map_->localMap(), t0, truth_.cells);
  for (const auto& key : moving) dynamic_cells_.push_back(CellSet::code(key));
}

}  // namespace ins_ndt_fdie::map_bench
