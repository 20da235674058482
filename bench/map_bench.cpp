/**
 * @brief `ins_ndt_fdie bench map`: the DynamicMap on the simulator. Local-map update cost per
 * scan against OcTree::insertPointCloud of the same scans (same run), memory, ghost cells of
 * moving objects, and drive-map precision/recall against the static world from the truth poses
 * and from each solution of a pipeline.
 */
#include "map_bench.h"

#include <sim_source.h>

#include "dynamic_map.h"

#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/pipeline.h>
#include <ins_ndt_fdie/plugin_loader.h>

#include <octomap/OcTree.h>

#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

namespace ins_ndt_fdie {
namespace {

const char* kUsage =
    "usage: ins_ndt_fdie bench map [--scenario S.yaml] [--duration S] [--resolution M] [--range "
    "M]\n"
    "         [--baseline-every N] [--pipeline P.yaml] [--solutions a,b,...] [--json F] [--md F]\n"
    "         [--params YAML]  (DynamicMap params over the bench's, e.g. '{local_map: {...}}')\n"
    "         [--truth-offsets M,M,...]  (more truth-pose drive maps, each pose shifted by M\n"
    "         metres horizontally: what a constant pose error costs the map)\n"
    "  1. truth poses: per-scan local-map update of DynamicMap vs OcTree::insertPointCloud of\n"
    "     the same scans (every N-th scan, default 10), memory, ghost cells 2 s after moving\n"
    "     objects left, drive-map precision/recall against the static world;\n"
    "  2. the pipeline (default launch_cfg/pipelines/ins_gnss_lidar.yaml) live on the scenario\n"
    "     with one DynamicMap per solution (default ins_gnss_fi,ndt,ndt_fde,ins_gnss_lidar,rts;\n"
    "     '-' skips part 2): the drive map of each against the same truth.\n";

struct Options {
  std::string scenario = "launch_cfg/scenarios/urban_loop.yaml";
  std::string pipeline = "launch_cfg/pipelines/ins_gnss_lidar.yaml";
  std::string solutions = "ins_gnss_fi,ndt,ndt_fde,ins_gnss_lidar,rts";
  double duration_s = -1.0, resolution_m = 0.2, range_m = 40.0;
  int baseline_every = 10;
  std::string json_path, md_path;
  std::string extra_params;  ///< DynamicMap params (YAML) over the bench's, for experiments
  std::vector<double> truth_offsets_m;  ///< horizontal pose offsets of more truth-pose maps
};

/** The direction of the injected pose offsets: horizontal, 30 deg from east, so that it is
 *  aligned with neither axis of the grid (an offset of a whole cell along an axis would shift
 *  the axis-aligned walls onto the next cells exactly). */
const Eigen::Vector3d kOffsetDirection(0.8660254037844386, 0.5, 0.0);

/** [m] A truth point this close to a cell face lies on it (the world's surfaces at whole
 *  metres and z = 0 are within float rounding of the faces of 0.2 m cells). */
constexpr double kFaceToleranceM = 1e-4;

class Feeder : public mrpt::system::CObservable {
 public:
  void send(const mrpt::system::mrptEvent& e) const { publishEvent(e); }
};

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

/** The DynamicMap params of the benchmark: resolution and range of the options. */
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

/** The static world's cells: each surface point in its floor() cell, and with the points on
 *  a cell face in both cells (CellSet). */
struct TruthCells {
  CellSet cells, on_faces;
};

/** The DynamicMap's drive-map row of the quality table. */
/** @param stamp_offset_s the scenario time of stamp t is t - stamp_offset_s (the pipeline's
 *  stamps are UTC, the truth run's scenario time). */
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

/** Part 1: the truth poses, scan by scan; the baseline gets the same points. */
class TruthRun {
 public:
  TruthRun(const sim::Simulation& simulation, const Options& o, const TruthCells& truth)
      : simulation_(simulation), o_(o), truth_(truth), baseline_(o.resolution_m) {
    PipelineContext context;
    context.static_transforms.push_back(
        {"base_link", "velodyne", simulation.lidar().bodyToLidar()});
    map_ = createMap(mapParams(o, "truth", ""), context);
    map_->observeBegin(feeder_);
    for (const double offset_m : o.truth_offsets_m) {
      offset_maps_.push_back(
          {offset_m, createMap(mapParams(o, "truth", ""), context), std::make_unique<Feeder>()});
      offset_maps_.back().map->observeBegin(*offset_maps_.back().feeder);
    }
  }

  void scan(size_t k) {
    const sim::SimulatedSweep sweep = simulation_.sweep(k);
    const double t0 = sweep.scan.t, period = simulation_.lidar().sweepPeriod();
    const LidarScanEvent scan_event(std::make_shared<LidarScan>(sweep.scan));
    for (; next_epoch_t_ <= t0 + period + 1e-9; next_epoch_t_ += 0.01) {
      feeder_.send(truthEpoch(simulation_.route(), next_epoch_t_));
      for (const OffsetMap& m : offset_maps_)
        m.feeder->send(
            truthEpoch(simulation_.route(), next_epoch_t_, m.offset_m * kOffsetDirection));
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

  void finish(MapBenchReport& report) {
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
  const std::vector<uint64_t>& dynamicCells() const { return dynamic_cells_; }

 private:
  /** The truth-deskewed returns in range, in the map: the baseline's input; the moving
   *  objects' cells go to the ghost tracker. */
  void trackMovingObjects(const sim::SimulatedSweep& sweep, const Eigen::Isometry3d& sensor,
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

  const sim::Simulation& simulation_;
  const Options& o_;
  const TruthCells& truth_;
  /** A truth-pose map whose poses are shifted by a constant horizontal offset. */
  struct OffsetMap {
    double offset_m;
    std::shared_ptr<DynamicMap> map;
    std::unique_ptr<Feeder> feeder;
  };

  std::shared_ptr<DynamicMap> map_;
  Feeder feeder_;
  std::vector<OffsetMap> offset_maps_;
  octomap::OcTree baseline_;
  GhostTracker ghosts_{2.0};
  std::vector<uint64_t> dynamic_cells_;
  double next_epoch_t_ = 0.0;
  std::vector<double> local_ms_, local_on_baseline_, baseline_ms_, prepare_, forget_, points_,
      updates_, local_wall_ms_, local_wall_on_baseline_, baseline_wall_ms_;
};

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream s(list);
  for (std::string item; std::getline(s, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

/** Part 2: the pipeline with one DynamicMap per solution, in the simulator's ENU frame. */
void runSolutions(const sim::Simulation& simulation, const sim::Scenario& scenario,
                  const Options& o, const TruthCells& truth,
                  const std::vector<uint64_t>& dynamic_cells, MapBenchReport& report) {
  PipelineConfig config = PipelineConfig::fromFile(o.pipeline);
  std::vector<PluginSpec> plugins;
  std::vector<std::string> observed = {kSensorsNode};  // each map sees everything
  for (const PluginSpec& spec : config.plugins)
    if (spec.class_name != "ins_ndt_fdie::DynamicMap") {
      plugins.push_back(spec);
      observed.push_back(spec.name);
    }
  std::string live_solution = config.baseline_solution;  // the rts map's scans wait on it
  for (const std::string& solution : split(o.solutions)) {
    PluginSpec spec;
    spec.module = "libins_ndt_fdie_dynamic_map.so";
    spec.class_name = "ins_ndt_fdie::DynamicMap";
    spec.name = "map_" + solution;
    spec.observes = observed;
    spec.params =
        solution == "rts" ? mapParams(o, live_solution, "rts") : mapParams(o, solution, "");
    plugins.push_back(spec);
  }
  config.plugins = plugins;
  auto source = std::make_unique<sim::SimSource>(sim::Simulation(scenario),
                                                 sim::SimSourceOptions::forTopics(config.topics));
  Pipeline pipeline(config, "", source->staticTransforms());
  Datum datum = pipeline.context().datum;  // shared with the plugins: the simulator's frame
  const sim::ScenarioHeader& h = scenario.header;
  datum.setIfUnset({h.origin_latitude_deg, h.origin_longitude_deg, h.origin_height_m});
  int last_decile = -1;
  pipeline.run(*source, [&](double f) {
    if (int(f * 10) != last_decile)
      std::fprintf(stderr, "  %s: %d%%\n", config.name.c_str(), 10 * (last_decile = int(f * 10)));
  });
  for (const auto& plugin : pipeline.plugins())
    if (const auto map = std::dynamic_pointer_cast<DynamicMap>(plugin))
      report.quality.push_back(qualityRow(plugin->name().substr(4), *map, truth, dynamic_cells,
                                          simulation, scenario.header.start_time_s));
}

bool parse(int argc, char** argv, Options* o) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--scenario")
      o->scenario = value;
    else if (flag == "--duration")
      o->duration_s = std::atof(value.c_str());
    else if (flag == "--resolution")
      o->resolution_m = std::atof(value.c_str());
    else if (flag == "--range")
      o->range_m = std::atof(value.c_str());
    else if (flag == "--baseline-every")
      o->baseline_every = std::atoi(value.c_str());
    else if (flag == "--pipeline")
      o->pipeline = value;
    else if (flag == "--solutions")
      o->solutions = value;
    else if (flag == "--json")
      o->json_path = value;
    else if (flag == "--md")
      o->md_path = value;
    else if (flag == "--params")
      o->extra_params = value;
    else if (flag == "--truth-offsets")
      for (const std::string& item : split(value))
        o->truth_offsets_m.push_back(std::atof(item.c_str()));
    else
      return false;
  }
  return argc % 2 == 1 && o->resolution_m > 0.0 && o->range_m > 0.0;
}

}  // namespace

int runMapBench(int argc, char** argv) {
  Options o;
  if (argc > 1 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::cout << kUsage;
    return 0;
  }
  if (!parse(argc, argv, &o)) {
    std::cerr << kUsage;
    return 2;
  }
  sim::Scenario scenario = sim::loadScenario(o.scenario);
  if (o.duration_s > 0.0) scenario.header.duration_s = o.duration_s;
  const sim::Simulation simulation(scenario);
  MapBenchReport report;
  report.scenario = o.scenario;
  report.pipeline = o.solutions == "-" ? "" : o.pipeline;
  report.duration_s = simulation.duration();
  report.resolution_m = o.resolution_m;
  report.range_m = o.range_m;
  report.azimuth_step_deg = scenario.lidar.azimuth_step_deg;
  const OccupancyGrid keys(o.resolution_m, OccupancyModel{});
  TruthCells truth;
  {
    const auto points = simulation.staticWorldPoints(0.5 * o.resolution_m, o.range_m + 5.0);
    truth.cells = CellSet(keys, points);
    truth.on_faces = CellSet(keys, points, kFaceToleranceM);
  }
  report.truth_cells = truth.cells.size();
  report.truth_cells_on_faces = truth.on_faces.size();
  std::fprintf(stderr, "bench map: %zu truth cells (%zu with the surfaces on faces in both)\n",
               truth.cells.size(), truth.on_faces.size());
  TruthRun truth_run(simulation, o, truth);
  for (size_t k = 0; k < simulation.sweepCount(); ++k) {
    truth_run.scan(k);
    if (k % 250 == 0)
      std::fprintf(stderr, "  truth poses: scan %zu / %zu\n", k, simulation.sweepCount());
  }
  truth_run.finish(report);
  if (o.solutions != "-")
    runSolutions(simulation, scenario, o, truth, truth_run.dynamicCells(), report);
  double load[1] = {0.0};
  if (getloadavg(load, 1) == 1) report.load_average_1min = load[0];
  const std::string md = mapBenchMarkdown(report);
  std::cout << md;
  if (!o.md_path.empty()) std::ofstream(o.md_path) << md;
  if (!o.json_path.empty() && !writeMapBenchJson(report, o.json_path)) {
    std::cerr << "bench map: cannot write " << o.json_path << "\n";
    return 1;
  }
  return 0;
}

}  // namespace ins_ndt_fdie

int main(int argc, char** argv) {
  try {
    return ins_ndt_fdie::runMapBench(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "bench map: " << e.what() << "\n";
    return 1;
  }
}
