/** @brief `ins_ndt_fdie run`: a pipeline over a bag, rawlog or scenario; trajectories and a report.
 */
#include "command_line.h"

#include <sim_source.h>

#include <ins_ndt_fdie/bag_source.h>
#include <ins_ndt_fdie/evaluation.h>
#include <ins_ndt_fdie/pipeline.h>
#include <ins_ndt_fdie/rawlog_source.h>
#include <ins_ndt_fdie/solution_files.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

namespace ins_ndt_fdie::apps {
namespace {

namespace fs = std::filesystem;

const char* kRunUsage =
    "usage: ins_ndt_fdie run --pipeline P.yaml (--bag B.bag | --rawlog R.rawlog | --scenario "
    "S.yaml)\n"
    "                        [--reference R.csv] [--topic ROLE=/topic ...] --out DIR [--quiet]\n"
    "  with --rawlog, --topic ROLE=SENSOR_LABEL keeps only the named sensors (all by default)\n"
    "  with --scenario, the simulator is the live source (only the pipeline's topics are\n"
    "  generated) and, without --reference, its truth is the reference (DIR/reference.csv)\n"
    "  writes DIR/trajectory.csv (primary solution), DIR/trajectory.tum,\n"
    "  DIR/trajectory_<solution>.csv for every other solution, DIR/run_summary.txt and, with a\n"
    "  reference, DIR/report.md, DIR/report.json and DIR/errors_<solution>.csv; with a scenario\n"
    "  also DIR/segments.csv and, with injected GNSS faults, DIR/faults.csv\n";

/** Prints progress to stderr: a bar on a terminal, a line every 10% otherwise (CI logs). */
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO)) {}
  void operator()(double fraction) {
    if (quiet_) return;
    const int percent = static_cast<int>(std::floor(std::clamp(fraction, 0.0, 1.0) * 100.0));
    if (tty_) {
      if (percent == last_percent_) return;
      const int filled = percent / 4;
      std::cerr << "\r[" << std::string(filled, '#') << std::string(25 - filled, ' ') << "] "
                << percent << "%" << (percent == 100 ? "\n" : "") << std::flush;
    } else if (percent / 10 != last_percent_ / 10) {
      std::cerr << "progress: " << percent << "%\n";
    }
    last_percent_ = percent;
  }

 private:
  bool quiet_, tty_;
  int last_percent_ = -1;
};

void applyTopicOverrides(const std::vector<std::string>& overrides, TopicMap& topics) {
  for (const auto& o : overrides) {
    const size_t eq = o.find('=');
    if (eq == std::string::npos)
      throw UsageError("run: --topic needs ROLE=/topic, got '" + o + "'");
    const std::string role = o.substr(0, eq);
    const auto& roles = TopicMap::knownRoles();
    if (std::find(roles.begin(), roles.end(), role) == roles.end())
      throw UsageError("run: --topic: unknown role '" + role + "'");
    topics.topic_by_role[role] = o.substr(eq + 1);
  }
}

/** Warns of every solution that published epochs but wrote no file (no datum). */
void warnOfUnwritten(const SolutionRecorder& recorder, const std::vector<std::string>& written) {
  for (const auto& [name, count] : recorder.epochCounts())
    if (std::find(written.begin(), written.end(), name) == written.end())
      std::cerr << "warning: solution '" << name << "' has no epochs\n";
}

/** The written trajectories read back from their CSVs, for the report (after the drive: the
 *  epochs are not held while it runs). */
std::vector<std::pair<std::string, Trajectory>> readWritten(const SolutionFiles& files,
                                                            const std::vector<std::string>& names) {
  std::vector<std::pair<std::string, Trajectory>> out;
  for (const auto& name : names) out.emplace_back(name, readTrajectoryCsv(files.csvPath(name)));
  return out;
}

void writeSummary(const Pipeline& pipeline, const SensorSource& source, const fs::path& out,
                  const std::string& error) {
  std::ostringstream s;
  s << "pipeline: " << pipeline.config().name << " (" << pipeline.config().path << ")\n";
  s << source.stats().summary() << "\n";
  for (const auto& plugin : pipeline.plugins()) {
    const HealthReport h = plugin->health();
    s << "plugin " << plugin->name() << ": " << toString(h.level) << " (" << h.reason << ")";
    for (const auto& [key, value] : h.values) s << " " << key << "=" << value;
    s << "\n";
  }
  for (const auto& [name, count] : pipeline.recorder().epochCounts())
    s << "solution " << name << ": " << count << " epochs\n";
  if (!error.empty()) s << "ERROR: " << error << "\n";
  std::cerr << s.str();
  std::ofstream((out / "run_summary.txt").string()) << s.str();
}

/** Passes only the listed streams (rawlogs name streams by sensorLabel, not by topic). */
class StreamFilterSource : public SensorSource {
 public:
  StreamFilterSource(std::unique_ptr<SensorSource> inner, std::set<std::string> streams)
      : inner_(std::move(inner)), streams_(std::move(streams)) {}
  std::optional<SensorMessage> next() override {
    while (auto m = inner_->next())
      if (streams_.count(m->stream)) return m;
    return std::nullopt;
  }
  std::pair<Time, Time> timeSpan() const override { return inner_->timeSpan(); }
  const InputStats& stats() const override { return inner_->stats(); }
  std::vector<StaticTransform> staticTransforms() const override {
    return inner_->staticTransforms();
  }

 private:
  std::unique_ptr<SensorSource> inner_;
  std::set<std::string> streams_;
};

/** The simulator as a source of the pipeline's topics (roles it does not use are not made). */
std::unique_ptr<SensorSource> openScenario(const std::string& path, const TopicMap& topics) {
  return sim::SimSource::fromFile(path, sim::SimSourceOptions::forTopics(topics));
}

std::unique_ptr<SensorSource> openSource(const CommandLine& cl, const TopicMap& topics) {
  const int kinds = cl.has("bag") + cl.has("rawlog") + cl.has("scenario");
  if (kinds != 1) throw UsageError("run: give exactly one of --bag, --rawlog, --scenario");
  if (cl.has("bag")) return std::make_unique<BagSource>(cl.get("bag"), topics);
  if (cl.has("scenario")) return openScenario(cl.get("scenario"), topics);
  RawlogSourceOptions options;
  options.reorder_window_s = topics.reorder_window_s;
  options.max_stamp_jump_s = topics.max_stamp_jump_s;
  auto rawlog = std::make_unique<RawlogSource>(cl.get("rawlog"), options);
  if (cl.getAll("topic").empty()) return rawlog;  // every sensor of the rawlog
  std::set<std::string> streams;
  for (const auto& o : cl.getAll("topic")) streams.insert(o.substr(o.find('=') + 1));
  return std::make_unique<StreamFilterSource>(std::move(rawlog), streams);
}

/** With a scenario and no --reference, the simulator's truth (also written to DIR). */
Trajectory scenarioTruth(const SensorSource& source, const fs::path& out, std::string& path) {
  const auto* simulated = dynamic_cast<const sim::SimSource*>(&source);
  if (!simulated) return {};
  constexpr double kTruthRate_hz = 100.0;
  Trajectory truth = sim::truthReference(simulated->simulation(), kTruthRate_hz);
  path = (out / "reference.csv").string();
  writeTrajectoryCsv(path, truth, "truth of the simulated scenario (body frame)");
  sim::writeSegmentsCsv((out / "segments.csv").string(), simulated->simulation());
  const auto& faults = simulated->gnssParams().faults;
  if (!faults.empty())
    sim::writeGnssFaultsCsv((out / "faults.csv").string(), faults,
                            simulated->simulation().scenario().header.start_time_s);
  return truth;
}

/** DIR/report.md, report.json and errors_<solution>.csv of the written solutions. */
void writeEvaluation(const PipelineConfig& config, const Trajectory& reference,
                     const std::string& reference_path,
                     const std::vector<std::pair<std::string, Trajectory>>& written,
                     const fs::path& out) {
  EvaluationReport report;
  report.title = config.name;
  report.reference_path = reference_path;
  report.baseline =
      config.baseline_solution.empty() ? written.front().first : config.baseline_solution;
  std::vector<NamedTrajectory> estimates;
  for (const auto& [name, trajectory] : written) {
    report.solutions.push_back(evaluateSolution(name, reference, trajectory));
    estimates.push_back({name, trajectory});
  }
  if (estimates.size() > 1) report.common = evaluateOnCommonEpochs(reference, estimates);
  writeReport(report, out.string());
  std::cout << reportMarkdown(report);
}

int runPipeline(const CommandLine& cl) {
  PipelineConfig config = PipelineConfig::fromFile(cl.get("pipeline"));
  applyTopicOverrides(cl.getAll("topic"), config.topics);
  const fs::path out = cl.get("out");
  fs::create_directories(out);
  Trajectory reference;
  std::string reference_path = cl.getOr("reference", "");
  if (!reference_path.empty()) reference = readTrajectoryCsv(reference_path);  // fail early
  std::unique_ptr<SensorSource> source = openSource(cl, config.topics);
  if (reference_path.empty()) reference = scenarioTruth(*source, out, reference_path);
  Pipeline pipeline(config, out.string(), source->staticTransforms());
  SolutionFiles files(out.string(), config.primary_solution, pipeline.context().datum);
  pipeline.recorder().streamTo([&files](const NavSolution& epoch) { files.add(epoch); });
  ProgressPrinter progress(cl.has("quiet"));
  std::string error;
  try {
    pipeline.run(*source, [&](double f) { progress(f); });
  } catch (const std::exception& e) {
    error = e.what();  // keep what was computed: outputs are still written below
  }
  const std::vector<std::string> written_names = files.finish();
  std::vector<std::string> all_written = written_names;
  for (const std::string& name : files.writtenInMapFrame()) {
    all_written.push_back(name);
    std::cerr << "ins_ndt_fdie run: no datum was set (no GNSS fix): solution '" << name
              << "' written to " << files.tumPath(name)
              << " in the pipeline's map frame only (no geodetic .csv, not evaluated)\n";
  }
  warnOfUnwritten(pipeline.recorder(), all_written);
  writeSummary(pipeline, *source, out, error);
  if (!reference.empty() && !written_names.empty())
    writeEvaluation(config, reference, reference_path, readWritten(files, written_names), out);
  if (!error.empty()) {
    std::cerr << "ins_ndt_fdie run: " << error << "\n";
    return 1;
  }
  if (all_written.empty()) {
    std::cerr << "ins_ndt_fdie run: no solution was produced (see run_summary.txt)\n";
    return 1;
  }
  return 0;
}

}  // namespace

int runCommand(const std::vector<std::string>& args) {
  CommandLine cl("run", kRunUsage);
  cl.option("pipeline", true)
      .option("bag", false)
      .option("rawlog", false)
      .option("scenario", false);
  cl.option("reference", false).option("topic", false, true).option("out", true).flag("quiet");
  return runSubcommand("run", kRunUsage, args, [&]() {
    cl.parse(args);
    return runPipeline(cl);
  });
}

}  // namespace ins_ndt_fdie::apps
