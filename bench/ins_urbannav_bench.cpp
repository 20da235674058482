/** @brief UrbanNav Table-4 benchmark: IMU generated from the reference + the real u-blox fixes. */
#include <command_line.h>
#include <bag_writer.h>
#include <imu_generator.h>
#include <reference_trajectory.h>

#include <ins_ndt_fdie/bag_source.h>
#include <ins_ndt_fdie/evaluation.h>
#include <ins_ndt_fdie/pipeline.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace ins_ndt_fdie;
namespace fs = std::filesystem;

namespace {

const char* kUsage =
    "usage: ins_ndt_fdie bench ins_urbannav --data DIR --pipeline P.yaml [--out DIR]\n"
    "         [--seed N] [--duration-s S] [--md OUT.md] [--json OUT.json] [--quiet]\n"
    "         [--initial-state-from-reference]\n"
    "  DIR: ../shared/data/real/urbannav_hk_tst (reference.csv, fix.bag). Generates a 100 Hz\n"
    "  tactical-grade IMU (PwrPak7 preset, seed N, default 1) from the SPAN-CPT reference,\n"
    "  merges it with the real u-blox fixes into OUT/drive.bag (/imu/data, /gnss/fix, /gnss/vel,\n"
    "  /tf_static), runs the pipeline (e.g. launch_cfg/pipelines/ins_gnss_fi_tactical.yaml) on\n"
    "  the first S seconds (default: all) and writes its outputs and the Table-4 report to OUT\n"
    "  (default: a new folder under the temp dir), the report also to --md / --json.\n"
    "  --initial-state-from-reference: the filters start from the reference's first epoch (as\n"
    "  the paper does) instead of aligning themselves from the fixes\n";

constexpr double kImuRate_hz = 100.0;

struct BenchOptions {
  fs::path data, pipeline, out;
  uint64_t seed = 1;
  double duration_s = INFINITY;
  bool quiet = false;
  bool initial_state_from_reference = false;
};

/** Writes the generated IMU and the real GNSS messages of [t0, t1] into one bag, in time order. */
size_t writeInputBag(const BenchOptions& o, const Trajectory& reference, const fs::path& bag_path,
                     Time t0, Time t1) {
  const Datum datum = Datum::fromOrigin(reference.front().position);
  const sim::ReferenceTrajectory motion(reference, datum);
  sim::ImuGeneratorParams imu_params;  // tactical preset (paper Table 2), every error on
  imu_params.rate_hz = kImuRate_hz;
  imu_params.seed = o.seed;
  sim::ImuGenerator imu(datum.origin(), imu_params);
  TopicMap topics;
  topics.topic_by_role = {{"gnss_fix", "/gnss/fix"}, {"gnss_velocity", "/gnss/vel"}};
  topics.required_roles = {"gnss_fix"};
  BagSource gnss((o.data / "fix.bag").string(), topics);
  BagWriter bag(bag_path.string());
  bag.writeStaticTransforms(BagExtrinsics(), t0);
  std::optional<SensorMessage> next_gnss = gnss.next();
  for (long k = 0;; ++k) {
    const Time t = t0 + static_cast<double>(k) / kImuRate_hz;
    if (t > t1) break;
    for (; next_gnss && stampOf(next_gnss->payload) <= t; next_gnss = gnss.next())
      if (stampOf(next_gnss->payload) >= t0) bag.write(*next_gnss);
    bag.write({"/imu/data", imu.sample(motion.at(t))});
  }
  bag.close();
  return bag.messagesWritten();
}

EvaluationReport runPipeline(const BenchOptions& o, const fs::path& bag_path,
                             const Trajectory& reference) {
  PipelineConfig config = PipelineConfig::fromFile(o.pipeline.string());
  if (o.initial_state_from_reference)  // the paper's protocol: start from the first epoch
    for (PluginSpec& p : config.plugins)
      if (p.params.has("filter"))
        p.params["initial_state_from_reference"] = (o.data / "reference.csv").string();
  BagSource source(bag_path.string(), config.topics);
  Pipeline pipeline(config, o.out.string(), source.staticTransforms());
  if (o.quiet)
    for (const auto& plugin : pipeline.plugins())
      plugin->setMinLoggingLevel(mrpt::system::LVL_WARN);
  pipeline.run(source);
  EvaluationReport report;
  report.title = config.name + " on urbannav_hk_tst (IMU generated from the reference)";
  report.reference_path = (o.data / "reference.csv").string();
  report.baseline =
      config.baseline_solution.empty() ? config.primary_solution : config.baseline_solution;
  const Datum& datum = pipeline.context().datum;
  std::vector<std::string> names = {config.primary_solution};  // primary first
  for (const auto& [name, epochs] : pipeline.recorder().solutions())
    if (name != config.primary_solution) names.push_back(name);
  std::vector<NamedTrajectory> estimates;
  for (const std::string& name : names) {
    const Trajectory estimate = pipeline.recorder().trajectory(name, datum);
    if (estimate.empty())
      throw std::runtime_error("ins_urbannav: solution '" + name + "' is empty");
    writeTrajectoryCsv((o.out / ("trajectory_" + name + ".csv")).string(), estimate,
                       "solution: " + name);
    report.solutions.push_back(evaluateSolution(name, reference, estimate));
    estimates.push_back({name, estimate});
  }
  if (estimates.size() > 1) report.common = evaluateOnCommonEpochs(reference, estimates);
  writeReport(report, o.out.string());
  return report;
}

std::string header(const BenchOptions& o, Time t0, Time t1, size_t messages) {
  std::ostringstream s;
  s << "# UrbanNav HK TST: INS/GNSS with and without fault isolation (paper Table 4)\n\n"
    << "Real u-blox F9P fixes (`fix.bag`, overconfident HDOP-based covariance) with a 100 Hz\n"
    << "tactical-grade IMU (PwrPak7 preset of the paper's Table 2, seed " << o.seed
    << ") generated from the SPAN-CPT reference (cubic splines through its 1 Hz epochs,\n"
    << "`sim::ReferenceTrajectory`); " << (t1 - t0) << " s, " << messages << " messages.\n"
    << "Pipeline `" << o.pipeline.filename().string() << "`; produced by\n"
    << "`ins_ndt_fdie bench ins_urbannav --data ../shared/data/real/urbannav_hk_tst --pipeline "
    << "launch_cfg/pipelines/" << o.pipeline.filename().string()
    << (o.initial_state_from_reference ? " --initial-state-from-reference" : "")
    << " --md ... --json ...`"
    << (o.initial_state_from_reference
            ? " (the filters start from the reference's first epoch, as in the paper).\n\n"
            : ".\n\n");
  return s.str();
}

int run(const apps::CommandLine& cl) {
  BenchOptions o;
  // Absolute: the pipeline resolves relative paths against its own folder.
  o.data = fs::absolute(cl.get("data")).lexically_normal();
  o.pipeline = cl.get("pipeline");
  o.seed = static_cast<uint64_t>(cl.getNumber("seed", 1.0));
  o.duration_s = cl.getNumber("duration-s", INFINITY);
  o.quiet = cl.has("quiet");
  o.initial_state_from_reference = cl.has("initial-state-from-reference");
  if (!(o.duration_s > 0.0)) throw apps::UsageError("ins_urbannav: --duration-s must be > 0");
  o.out = cl.has("out")
              ? fs::path(cl.get("out"))
              : fs::temp_directory_path() / ("ins_urbannav_" + std::to_string(::getpid()));
  fs::create_directories(o.out);
  const Trajectory reference = readTrajectoryCsv((o.data / "reference.csv").string());
  if (reference.size() < 2) throw std::runtime_error("ins_urbannav: reference has < 2 epochs");
  const Time t0 = reference.front().time_s;
  const Time t1 = std::min(reference.back().time_s, t0 + o.duration_s);
  const fs::path bag_path = o.out / "drive.bag";
  const size_t messages = writeInputBag(o, reference, bag_path, t0, t1);
  const EvaluationReport report = runPipeline(o, bag_path, reference);
  const std::string markdown = header(o, t0, t1, messages) + reportMarkdown(report);
  std::cout << markdown << "outputs: " << o.out.string() << "\n";
  if (cl.has("md")) std::ofstream(cl.get("md")) << markdown;
  if (cl.has("json")) std::ofstream(cl.get("json")) << reportJson(report);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  apps::CommandLine cl("bench ins_urbannav", kUsage);
  cl.option("data", true).option("pipeline", true).option("out", false).option("seed", false);
  cl.option("duration-s", false).option("md", false).option("json", false).flag("quiet");
  cl.flag("initial-state-from-reference");
  const std::vector<std::string> args(argv + 1, argv + argc);
  return apps::runSubcommand("bench ins_urbannav", kUsage, args, [&]() {
    cl.parse(args);
    return run(cl);
  });
}
