/** @brief `ins_ndt_fdie eval`: accuracy of estimated trajectories against a reference. */
#include "command_line.h"

#include <ins_ndt_fdie/evaluation.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <set>

namespace ins_ndt_fdie::apps {
namespace {

const char* kEvalUsage =
    "usage: ins_ndt_fdie eval --reference R.csv --estimate [NAME=]E.csv [--estimate ...]\n"
    "                         [--baseline NAME] [--title T] [--datum map_origin.yaml]\n"
    "                         [--max-gap-s 2.5] [--min-course-speed-mps 1.0]\n"
    "                         [--epochs auto|estimate|reference] --out DIR\n"
    "  Evaluates every estimate at its own epochs against the reference, interpolated\n"
    "  linearly (never extrapolated, not across gaps longer than --max-gap-s), or, when the\n"
    "  reference is sparser than the estimate (--epochs auto, the default), at the reference's\n"
    "  epochs with the estimate interpolated (not across gaps of 2.5 of its epoch intervals).\n"
    "  --estimate   a reference-format CSV, or a TUM file if it ends in .tum; NAME defaults to\n"
    "               the file stem. TUM positions are ENU in --datum, or, without --datum, in\n"
    "               the ENU frame at the reference's first epoch.\n"
    "  --baseline   the estimate the improvement % is computed against (default: the first)\n"
    "  --min-course-speed-mps  below this reference speed along/cross use its heading\n"
    "  Prints the Markdown report; writes DIR/report.md, DIR/report.json and\n"
    "  DIR/errors_<NAME>.csv (time_s,east_m,north_m,up_m,along_m,cross_m,horizontal_m,spatial_m)\n";

struct EstimateFile {
  std::string name, path;
};

struct EvalArguments {
  std::string reference_path, baseline, title, datum_path, out_dir;
  std::vector<EstimateFile> estimates;
  EvaluationOptions options;
};

/**
 * "NAME=path" or "path" (named by its stem). Names may hold '/' ("INS/GNSS=out/a.csv"), so a
 * spec is split at its first '=' unless the whole spec is an existing file.
 */
EstimateFile parseEstimate(const std::string& spec) {
  const size_t equals = spec.find('=');
  std::error_code ignored;
  EstimateFile file;
  if (equals != std::string::npos && !std::filesystem::is_regular_file(spec, ignored)) {
    file.name = spec.substr(0, equals);
    file.path = spec.substr(equals + 1);
    if (file.name.empty() || file.path.empty())
      throw UsageError("eval: --estimate needs NAME=FILE or FILE, got '" + spec + "'");
  } else {
    file.path = spec;
    file.name = std::filesystem::path(spec).stem().string();
  }
  return file;
}

EvalArguments parseArguments(const std::vector<std::string>& args) {
  CommandLine cl("eval", kEvalUsage);
  cl.option("reference", true).option("estimate", true, true).option("baseline", false);
  cl.option("title", false).option("datum", false).option("out", true);
  cl.option("max-gap-s", false).option("min-course-speed-mps", false).option("epochs", false);
  cl.parse(args);
  EvalArguments a;
  a.reference_path = cl.get("reference");
  a.title = cl.getOr("title", "");
  a.datum_path = cl.getOr("datum", "");
  a.out_dir = cl.get("out");
  a.options.max_reference_gap_s = cl.getNumber("max-gap-s", a.options.max_reference_gap_s);
  a.options.min_speed_for_course_mps =
      cl.getNumber("min-course-speed-mps", a.options.min_speed_for_course_mps);
  const std::string epochs = cl.getOr("epochs", "auto");
  if (epochs == "estimate") {
    a.options.epochs = EvaluationEpochs::kEstimate;
  } else if (epochs == "reference") {
    a.options.epochs = EvaluationEpochs::kReference;
  } else if (epochs != "auto") {
    throw UsageError("eval: --epochs must be auto, estimate or reference, not '" + epochs + "'");
  }
  if (!(a.options.max_reference_gap_s > 0.0) || !(a.options.min_speed_for_course_mps >= 0.0))
    throw UsageError("eval: --max-gap-s must be > 0 and --min-course-speed-mps >= 0");
  std::set<std::string> names;
  for (const std::string& spec : cl.getAll("estimate")) {
    a.estimates.push_back(parseEstimate(spec));
    if (!names.insert(a.estimates.back().name).second)
      throw UsageError("eval: two estimates are named '" + a.estimates.back().name +
                       "'; name them with --estimate NAME=FILE");
  }
  a.baseline = cl.getOr("baseline", a.estimates.front().name);
  if (!names.count(a.baseline))
    throw UsageError("eval: --baseline '" + a.baseline + "' is not the name of an estimate");
  return a;
}

bool isTumFile(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".tum";
}

/** TUM carries local ENU positions, so it needs the datum they were written in. */
Datum tumDatum(const EvalArguments& a, const Trajectory& reference) {
  const Datum datum = a.datum_path.empty() ? Datum::fromOrigin(reference.front().position)
                                           : Datum::fromFile(a.datum_path);
  const Geodetic& origin = datum.origin();
  std::cerr << "ins_ndt_fdie eval: TUM positions read as ENU at " << std::setprecision(10)
            << origin.latitude_deg << ", " << origin.longitude_deg << ", " << origin.height_m
            << " m (" << (a.datum_path.empty() ? "the reference's first epoch" : a.datum_path)
            << ")\n";
  return datum;
}

EvaluationReport evaluateAll(const EvalArguments& a) {
  const Trajectory reference = readTrajectoryCsv(a.reference_path);
  if (reference.empty()) throw std::runtime_error(a.reference_path + ": no epochs");
  EvaluationReport report;
  report.title = a.title;
  report.reference_path = a.reference_path;
  report.baseline = a.baseline;
  std::optional<Datum> datum;
  std::vector<NamedTrajectory> estimates;
  for (const EstimateFile& file : a.estimates) {
    if (isTumFile(file.path) && !datum) datum = tumDatum(a, reference);
    const Trajectory estimate =
        isTumFile(file.path) ? readTrajectoryTum(file.path, *datum) : readTrajectoryCsv(file.path);
    if (estimate.empty()) throw std::runtime_error(file.path + ": no epochs");
    report.solutions.push_back(evaluateSolution(file.name, reference, estimate, a.options));
    estimates.push_back({file.name, estimate});
  }
  if (estimates.size() > 1) report.common = evaluateOnCommonEpochs(reference, estimates, a.options);
  return report;
}

}  // namespace

int evalCommand(const std::vector<std::string>& args) {
  return runSubcommand("eval", kEvalUsage, args, [&]() {
    const EvalArguments arguments = parseArguments(args);
    const EvaluationReport report = evaluateAll(arguments);
    writeReport(report, arguments.out_dir);
    std::cout << reportMarkdown(report);
    return 0;
  });
}

}  // namespace ins_ndt_fdie::apps
