/**
 * @brief `ins_ndt_fdie bench ndt_sim`: NDT pipelines live on the simulator, measured per scan
 * against the truth (cost by stage, registration error, KITTI drift, IDM share per segment).
 */
#include "ndt_sim_report.h"

#include <sim_source.h>

#include <ins_ndt_fdie/evaluation.h>
#include <ins_ndt_fdie/events.h>
#include <ins_ndt_fdie/pipeline.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace ins_ndt_fdie {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "usage: ins_ndt_fdie bench ndt_sim [--scenario S.yaml] [--duration S] [--azimuth-step DEG]\n"
    "         [--pipeline P.yaml ...] [--threads N] [--out DIR] [--json OUT.json] [--md OUT.md]\n"
    "  runs each pipeline (default: launch_cfg/pipelines/ins_gnss_fi_ndt.yaml and\n"
    "  ndt_odometry.yaml) live on the scenario (default launch_cfg/scenarios/urban_loop.yaml)\n"
    "  and reports per-scan cost by stage, scan-to-scan and absolute errors against the truth,\n"
    "  KITTI drift over 100..800 m with height drift apart, and the IDM-NDT share per segment\n"
    "  type. --duration truncates the drive (0: whole); --threads sets matcher.num_threads.\n";

struct Options {
  std::string scenario = "launch_cfg/scenarios/urban_loop.yaml";
  std::vector<std::string> pipelines;
  double duration_s = -1.0;        ///< < 0: the scenario's
  double azimuth_step_deg = -1.0;  ///< < 0: the scenario's
  int threads = 0;                 ///< 0: the params'
  std::string out_dir, json_path, md_path;
};

/** Collects every ScanMatchEvent of the plugins it observes. */
class ScanCollector : public mrpt::system::CObserver {
 public:
  std::vector<ScanMatch> scans;

 protected:
  void OnEvent(const mrpt::system::mrptEvent& e) override {
    if (auto* s = e.getAs<ScanMatchEvent>()) scans.push_back(s->match);
  }
};

std::string labelAt(const std::vector<sim::Segment>& segments, double t) {
  for (const sim::Segment& s : segments)
    if (t >= s.t_start_s && t < s.t_end_s) return s.label;
  return segments.empty() ? "none" : segments.back().label;
}

sim::Scenario loadScenario(const Options& o) {
  sim::Scenario scenario = sim::loadScenario(o.scenario);
  if (o.duration_s >= 0.0) scenario.header.duration_s = o.duration_s;
  if (o.azimuth_step_deg > 0.0) scenario.lidar.azimuth_step_deg = o.azimuth_step_deg;
  return scenario;
}

std::unique_ptr<sim::SimSource> openSource(const sim::Scenario& scenario, const TopicMap& topics) {
  return std::make_unique<sim::SimSource>(sim::Simulation(scenario),
                                          sim::SimSourceOptions::forTopics(topics));
}

/** Absolute errors of the solution (and of its prior) when the pipeline has a datum. */
void addAbsoluteErrors(const Pipeline& pipeline, const sim::Simulation& simulation,
                       const std::vector<SimScanRecord>& records, SimPipelineStats* stats) {
  const Datum& datum = pipeline.context().datum;
  if (!datum.isSet()) return;
  const Trajectory truth = sim::truthReference(simulation, 100.0);
  const Trajectory ndt = pipeline.recorder().trajectory(stats->solution, datum);
  if (ndt.empty()) return;
  const SolutionEvaluation e = evaluateSolution(stats->solution, truth, ndt);
  std::vector<double> e2, e3;
  std::map<std::string, std::vector<double>> by_segment;
  const double t0 = simulation.scenario().header.start_time_s;
  const auto segments = simulation.segments();
  for (const EpochError& epoch : e.epochs) {
    e2.push_back(epoch.horizontal_m);
    e3.push_back(epoch.spatial_m);
    by_segment[labelAt(segments, epoch.time_s - t0)].push_back(epoch.horizontal_m);
  }
  stats->has_absolute = true;
  stats->absolute_2d_m = spreadOf(e2);
  stats->absolute_3d_m = spreadOf(e3);
  stats->absolute_2d_rmse_m = e.stat(ErrorComponent::k2D).rmse;
  for (auto& [label, values] : by_segment) stats->segments[label].absolute_2d_m = spreadOf(values);
  if (stats->prior_solution.empty()) return;
  const Trajectory prior = pipeline.recorder().trajectory(stats->prior_solution, datum);
  if (prior.empty()) return;
  const SolutionEvaluation p = evaluateSolution(stats->prior_solution, truth, prior);
  std::vector<double> p2, p3;
  for (const EpochError& epoch : p.epochs)
    p2.push_back(epoch.horizontal_m), p3.push_back(epoch.spatial_m);
  stats->prior_2d_m = spreadOf(p2);
  stats->prior_3d_m = spreadOf(p3);
  stats->prior_2d_rmse_m = p.stat(ErrorComponent::k2D).rmse;
}

SimPipelineStats runOne(const std::string& pipeline_path, const sim::Scenario& scenario,
                        const Options& o, double* mean_points) {
  PipelineConfig config = PipelineConfig::fromFile(pipeline_path);
  for (PluginSpec& spec : config.plugins)
    if (o.threads > 0 && spec.params.has("matcher"))
      spec.params["matcher"]["num_threads"] = o.threads;
  std::unique_ptr<sim::SimSource> source = openSource(scenario, config.topics);
  const std::string out = o.out_dir.empty() ? "" : (fs::path(o.out_dir) / config.name).string();
  if (!out.empty()) fs::create_directories(out);
  Pipeline pipeline(config, out, source->staticTransforms());
  ScanCollector collector;
  for (const auto& plugin : pipeline.plugins()) collector.observeBegin(*plugin);
  const auto start = std::chrono::steady_clock::now();
  int last_decile = -1;
  pipeline.run(*source, [&](double f) {
    const int decile = static_cast<int>(f * 10.0);
    if (decile == last_decile) return;
    last_decile = decile;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "  %s: %3d%% after %.0f s (%zu scans)\n", config.name.c_str(), 10 * decile,
                 s, collector.scans.size());
  });
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const sim::Simulation& simulation = source->simulation();
  const auto segments = simulation.segments();
  std::vector<SimScanRecord> records;
  for (const ScanMatch& m : collector.scans) {
    const double t = m.t - scenario.header.start_time_s;
    records.push_back({m, simulation.route().poseAt(t), labelAt(segments, t)});
  }
  SimPipelineStats stats = scanStatistics(records);
  stats.pipeline = config.name;
  stats.solution = config.primary_solution;
  stats.prior_solution = config.baseline_solution == config.primary_solution
                             ? std::string()
                             : config.baseline_solution;
  stats.run_wall_s = wall_s;
  stats.threads = 1;
  for (const PluginSpec& spec : config.plugins)
    if (spec.params.has("matcher") && spec.params["matcher"].has("num_threads"))
      stats.threads = spec.params["matcher"]["num_threads"].as<int>();
  addAbsoluteErrors(pipeline, simulation, records, &stats);
  if (source->sweepsEmitted() > 0)
    *mean_points = static_cast<double>(source->pointsEmitted()) / source->sweepsEmitted();
  return stats;
}

enum class Parsed { kRun, kHelp, kError };

Parsed parse(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") return Parsed::kHelp;
    if (i + 1 >= argc) return Parsed::kError;
    const std::string value = argv[++i];
    if (flag == "--scenario")
      o->scenario = value;
    else if (flag == "--pipeline")
      o->pipelines.push_back(value);
    else if (flag == "--duration")
      o->duration_s = std::atof(value.c_str());
    else if (flag == "--azimuth-step")
      o->azimuth_step_deg = std::atof(value.c_str());
    else if (flag == "--threads")
      o->threads = std::atoi(value.c_str());
    else if (flag == "--out")
      o->out_dir = value;
    else if (flag == "--json")
      o->json_path = value;
    else if (flag == "--md")
      o->md_path = value;
    else
      return Parsed::kError;
  }
  if (o->pipelines.empty())
    o->pipelines = {"launch_cfg/pipelines/ins_gnss_fi_ndt.yaml",
                    "launch_cfg/pipelines/ndt_odometry.yaml"};
  return Parsed::kRun;
}

}  // namespace

int runNdtSimBench(int argc, char** argv) {
  Options o;
  const Parsed parsed = parse(argc, argv, &o);
  if (parsed != Parsed::kRun) {
    (parsed == Parsed::kHelp ? std::cout : std::cerr) << kUsage;
    return parsed == Parsed::kHelp ? 0 : 2;
  }
  const sim::Scenario scenario = loadScenario(o);
  SimBenchReport report;
  report.scenario = o.scenario;
  report.azimuth_step_deg = scenario.lidar.azimuth_step_deg;
  for (const std::string& path : o.pipelines) {
    report.runs.push_back(runOne(path, scenario, o, &report.mean_points_per_scan));
    report.duration_s = report.runs.back().drive_s;
  }
  double load[1] = {0.0};
  if (getloadavg(load, 1) == 1) report.load_average_1min = load[0];
  const std::string md = simBenchMarkdown(report);
  std::cout << md;
  if (!o.md_path.empty()) std::ofstream(o.md_path) << md;
  if (!o.json_path.empty() && !writeSimBenchJson(report, o.json_path)) {
    std::cerr << "bench ndt_sim: cannot write " << o.json_path << "\n";
    return 1;
  }
  return 0;
}

}  // namespace ins_ndt_fdie

int main(int argc, char** argv) {
  try {
    return ins_ndt_fdie::runNdtSimBench(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "bench ndt_sim: " << e.what() << "\n";
    return 1;
  }
}
