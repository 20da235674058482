/**
 * @brief `ins_ndt_fdie bench map`: the DynamicMap on the simulator. Local-map update cost per
 * scan against OcTree::insertPointCloud of the same scans (same run), memory, ghost cells of
 * moving objects, and drive-map precision/recall against the static world from the truth poses
 * (part 1, map_bench_truth_run.h) and from each solution of a pipeline (part 2, here).
 */
#include "map_bench.h"
#include "map_bench_truth_run.h"

#include <ins_ndt_fdie/config.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

namespace ins_ndt_fdie {
namespace {

using map_bench::Options;
using map_bench::TruthCells;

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
    spec.params = solution == "rts" ? map_bench::mapParams(o, live_solution, "rts")
                                    : map_bench::mapParams(o, solution, "");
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
      report.quality.push_back(map_bench::qualityRow(plugin->name().substr(4), *map, truth,
                                                     dynamic_cells, simulation,
                                                     scenario.header.start_time_s));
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
    truth.on_faces = CellSet(keys, points, map_bench::kFaceToleranceM);
  }
  report.truth_cells = truth.cells.size();
  report.truth_cells_on_faces = truth.on_faces.size();
  std::fprintf(stderr, "bench map: %zu truth cells (%zu with the surfaces on faces in both)\n",
               truth.cells.size(), truth.on_faces.size());
  map_bench::TruthRun truth_run(simulation, o, truth);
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
