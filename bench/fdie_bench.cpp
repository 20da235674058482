/**
 * @brief `ins_ndt_fdie bench fdie`: pipelines x scenarios x seeds on the simulator against its
 * truth: the paper's Tables 4-6 per segment type, the FDE's and FDI's counts, the NEES of the
 * NDT covariances, spreads over seeds and the per-seed improvement against the baseline.
 */
#include "fdie_bench_report.h"
#include "fdie_bench_scan_csv.h"

#include <gnss_faults.h>
#include <sim_source.h>

#include <ins_ndt_fdie/events.h>
#include <ins_ndt_fdie/pipeline.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace ins_ndt_fdie::bench {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "usage: ins_ndt_fdie bench fdie [--scenario S.yaml ...] [--seeds LIST] [--pipeline P.yaml "
    "...]\n"
    "         [--duration S] [--out DIR] [--json OUT.json] [--md OUT.md]\n"
    "  runs every pipeline (default launch_cfg/pipelines/paper_tables.yaml: every row of the\n"
    "  paper's Tables 4-6 in one run) on every scenario (default urban_loop.yaml) once per seed\n"
    "  (LIST: 'own' = the scenario's seed, N, A-B, comma separated; default 'own') and reports\n"
    "  per pipeline the Tables 4-6 statistics of every solution overall and per segment type,\n"
    "  the improvement against the pipeline's baseline solution per seed, the FDE's decisions,\n"
    "  the FDI's branches and the NEES of the NDT covariances. --duration truncates each drive;\n"
    "  the Markdown and JSON are rewritten after every run (a cut sweep keeps its results).\n";

struct Options {
  std::vector<std::string> scenarios, pipelines;
  std::vector<std::string> seed_items;
  double duration_s = -1.0;
  std::string out_dir, json_path, md_path;
};

/** Every ScanMatch of the matchers and every FdieDecision, by publishing plugin/solution. */
class Collector : public mrpt::system::CObserver {
 public:
  std::map<std::string, std::vector<ScanMatch>> scans;         ///< by source
  std::map<std::string, std::vector<FdieDecision>> decisions;  ///< by solution

 protected:
  void OnEvent(const mrpt::system::mrptEvent& e) override {
    if (auto* s = e.getAs<ScanMatchEvent>()) scans[s->source].push_back(s->match);
    if (auto* d = e.getAs<FdieDecisionEvent>())
      decisions[d->decision.solution].push_back(d->decision);
  }
};

std::string labelAt(const std::vector<sim::Segment>& segments, double t) {
  for (const sim::Segment& s : segments)
    if (t >= s.t_start_s && t < s.t_end_s) return s.label;
  return segments.empty() ? "none" : segments.back().label;
}

/** "own,1-3,7" -> the scenario's seed, 1, 2, 3, 7. Throws on a malformed item. */
std::vector<int> seedsOf(const std::vector<std::string>& items, int own_seed) {
  std::vector<int> seeds;
  for (const std::string& list : items) {
    size_t start = 0;
    while (start <= list.size()) {
      const size_t comma = list.find(',', start);
      const std::string item =
          list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      start = comma == std::string::npos ? list.size() + 1 : comma + 1;
      if (item.empty()) continue;
      if (item == "own") {
        seeds.push_back(own_seed);
        continue;
      }
      const size_t dash = item.find('-');
      char* end = nullptr;
      const long a = std::strtol(item.c_str(), &end, 10);
      const long b = dash == std::string::npos ? a : std::strtol(item.c_str() + dash + 1, &end, 10);
      if (*end != '\0' || a < 0 || b < a || b - a > 1000)
        throw std::runtime_error("--seeds: cannot read '" + item + "' (own, N or A-B)");
      for (long s = a; s <= b; ++s) seeds.push_back(static_cast<int>(s));
    }
  }
  if (seeds.empty()) seeds.push_back(own_seed);
  return seeds;
}

/** Position errors (estimate - truth, ENU) of a solution by epoch time. */
std::map<double, Eigen::Vector3d> errorsByTime(const SolutionEvaluation& e) {
  std::map<double, Eigen::Vector3d> out;
  for (const EpochError& epoch : e.epochs)
    out[epoch.time_s] = Eigen::Vector3d(epoch.east_m, epoch.north_m, epoch.up_m);
  return out;
}

/** DIR/report.md, report.json, errors_<solution>.csv, segments.csv and faults.csv (if any):
 *  the files `run --scenario` writes, so that scripts/integrity_report.py reads a bench run. */
void writeRunFiles(const std::string& out, const sim::SimSource& source, EvaluationReport& report) {
  if (report.solutions.empty()) return;
  bool baseline_found = false;
  for (const SolutionEvaluation& e : report.solutions) baseline_found |= e.name == report.baseline;
  if (!baseline_found) report.baseline = report.solutions.front().name;
  writeReport(report, out);
  sim::writeSegmentsCsv((fs::path(out) / "segments.csv").string(), source.simulation());
  const auto& faults = source.gnssParams().faults;
  if (!faults.empty())
    sim::writeGnssFaultsCsv((fs::path(out) / "faults.csv").string(), faults,
                            source.simulation().scenario().header.start_time_s);
}

RunStats runOne(const std::string& pipeline_path, const std::string& scenario_path, int seed,
                const Options& o) {
  sim::Scenario scenario = sim::loadScenario(scenario_path);
  scenario.header.seed = seed;
  if (o.duration_s >= 0.0) scenario.header.duration_s = o.duration_s;
  const PipelineConfig config = PipelineConfig::fromFile(pipeline_path);
  auto source = std::make_unique<sim::SimSource>(sim::Simulation(scenario),
                                                 sim::SimSourceOptions::forTopics(config.topics));
  std::string out;
  if (!o.out_dir.empty()) {
    out = (fs::path(o.out_dir) /
           (config.name + "_" + scenario.header.name + "_" + std::to_string(seed)))
              .string();
    fs::create_directories(out);
  }
  Pipeline pipeline(config, out, source->staticTransforms());
  Collector collector;
  for (const auto& plugin : pipeline.plugins()) collector.observeBegin(*plugin);
  const auto start = std::chrono::steady_clock::now();
  pipeline.run(*source, {});
  RunStats run;
  run.pipeline = config.name;
  run.scenario = scenario.header.name;
  run.seed = seed;
  run.baseline = config.baseline_solution;
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const sim::Simulation& simulation = source->simulation();
  run.drive_s = simulation.route().duration();
  if (scenario.header.duration_s > 0.0)
    run.drive_s = std::min(run.drive_s, scenario.header.duration_s);
  const Datum& datum = pipeline.context().datum;
  if (!datum.isSet()) throw std::runtime_error(config.name + ": no datum (no GNSS fix?)");
  const Trajectory truth = sim::truthReference(simulation, 100.0);
  const double t0 = scenario.header.start_time_s;
  const auto segments = simulation.segments();
  std::map<std::string, std::map<double, Eigen::Vector3d>> errors;  // by solution
  EvaluationReport report;  // the run's files in DIR, as `run --scenario` writes them
  report.title = config.name;
  report.reference_path = "the simulator's truth";
  report.baseline = config.baseline_solution;
  for (const auto& [name, solutions] : pipeline.recorder().solutions()) {
    const Trajectory estimate = pipeline.recorder().trajectory(name, datum);
    if (estimate.empty()) continue;
    EvaluationOptions options;
    options.epochs = EvaluationEpochs::kEstimate;
    const SolutionEvaluation e = evaluateSolution(name, truth, estimate, options);
    report.solutions.push_back(e);
    std::vector<std::string> labels;
    for (const EpochError& epoch : e.epochs) labels.push_back(labelAt(segments, epoch.time_s - t0));
    run.solutions.push_back(solutionStats(e, labels));
    errors[name] = errorsByTime(e);
    addPositionNees(run.solutions.back(), solutions, errors[name],
                    [&](double t) { return labelAt(segments, t - t0); });
  }
  if (!out.empty()) writeRunFiles(out, *source, report);
  // Matchers: their scans with the truth; a matcher's solution is named by its params.
  std::map<std::string, std::vector<TruthScan>> scans_by_solution;
  for (const PluginSpec& spec : config.plugins) {
    if (spec.class_name != "ins_ndt_fdie::NdtMatcher") continue;
    const std::string solution = spec.params.has("solution_name")
                                     ? spec.params["solution_name"].as<std::string>()
                                     : spec.name;
    std::vector<TruthScan>& scans = scans_by_solution[spec.name];
    for (const ScanMatch& m : collector.scans[spec.name])
      scans.push_back({m, simulation.route().poseAt(m.t - t0), labelAt(segments, m.t - t0)});
    run.matchers.push_back(matcherStats(solution, scans, errors[solution]));
  }
  // Arbitrators: their decisions against the matcher they follow.
  for (const PluginSpec& spec : config.plugins) {
    if (spec.class_name != "ins_ndt_fdie::FdieArbitrator") continue;
    const std::string solution = spec.params["solution_name"].as<std::string>();
    const std::string matcher = spec.params["scan_match_source"].as<std::string>();
    std::string matcher_solution = matcher;
    for (const PluginSpec& ms : config.plugins)
      if (ms.name == matcher && ms.params.has("solution_name"))
        matcher_solution = ms.params["solution_name"].as<std::string>();
    run.fde[solution] = fdeStats(collector.decisions[solution], scans_by_solution[matcher],
                                 errors[matcher_solution]);
    if (!out.empty()) {
      const auto& states = pipeline.recorder().solutions();
      const auto ins = states.find(run.baseline);
      writeTruthScansCsv((fs::path(out) / ("truth_scans_" + solution + ".csv")).string(),
                         scans_by_solution[matcher], errors[matcher_solution],
                         ins == states.end() ? std::vector<NavSolution>{} : ins->second,
                         errors[run.baseline], collector.decisions[solution]);
    }
  }
  return run;
}

enum class Parsed { kRun, kHelp, kError };

Parsed parse(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") return Parsed::kHelp;
    if (i + 1 >= argc) return Parsed::kError;
    const std::string value = argv[++i];
    if (flag == "--scenario")
      o->scenarios.push_back(value);
    else if (flag == "--pipeline")
      o->pipelines.push_back(value);
    else if (flag == "--seeds")
      o->seed_items.push_back(value);
    else if (flag == "--duration")
      o->duration_s = std::atof(value.c_str());
    else if (flag == "--out")
      o->out_dir = value;
    else if (flag == "--json")
      o->json_path = value;
    else if (flag == "--md")
      o->md_path = value;
    else
      return Parsed::kError;
  }
  if (o->scenarios.empty()) o->scenarios = {"launch_cfg/scenarios/urban_loop.yaml"};
  if (o->pipelines.empty()) o->pipelines = {"launch_cfg/pipelines/paper_tables.yaml"};
  return Parsed::kRun;
}

int runFdieBench(int argc, char** argv) {
  Options o;
  const Parsed parsed = parse(argc, argv, &o);
  if (parsed != Parsed::kRun) {
    (parsed == Parsed::kHelp ? std::cout : std::cerr) << kUsage;
    return parsed == Parsed::kHelp ? 0 : 2;
  }
  FdieBenchReport report;
  for (const std::string& scenario_path : o.scenarios) {
    const int own_seed = sim::loadScenario(scenario_path).header.seed;
    for (int seed : seedsOf(o.seed_items, own_seed)) {
      for (const std::string& pipeline_path : o.pipelines) {
        std::fprintf(stderr, "bench fdie: %s on %s, seed %d ...\n", pipeline_path.c_str(),
                     scenario_path.c_str(), seed);
        report.runs.push_back(runOne(pipeline_path, scenario_path, seed, o));
        std::fprintf(stderr, "  done in %.0f s\n", report.runs.back().wall_s);
        writeReport(report, o.md_path, o.json_path);
      }
    }
  }
  std::cout << fdieBenchMarkdown(report);
  return 0;
}

}  // namespace
}  // namespace ins_ndt_fdie::bench

int main(int argc, char** argv) {
  try {
    return ins_ndt_fdie::bench::runFdieBench(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "bench fdie: " << e.what() << "\n";
    return 1;
  }
}
