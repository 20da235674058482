/** @brief Markdown (paper Tables 4-6 layout), JSON and per-epoch CSV forms of an evaluation. */
#include <ins_ndt_fdie/evaluation.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace ins_ndt_fdie {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMarkdownDecimals = 3;

constexpr ErrorComponent kAllComponents[kErrorComponentCount] = {
    ErrorComponent::kEast,  ErrorComponent::kNorth, ErrorComponent::kUp, ErrorComponent::kAlong,
    ErrorComponent::kCross, ErrorComponent::k2D,    ErrorComponent::k3D};

std::string formatFixed(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

std::string formatPercent(double percent) {
  return std::isfinite(percent) ? formatFixed(percent, 1) + "%" : "n/a";
}

/** A '|' inside a cell would end it. */
std::string markdownCell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return out;
}

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (const unsigned char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof(escaped), "\\u%04x", c);
          out += escaped;
        } else {
          out += static_cast<char>(c);  // UTF-8 bytes pass through unchanged
        }
    }
  }
  return out + "\"";
}

/** JSON has no NaN or Infinity: they become null. 10 digits: sub-nanometre for errors < 10 m. */
std::string jsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  char text[40];
  std::snprintf(text, sizeof(text), "%.10g", value);
  return text;
}

const SolutionEvaluation* findSolution(const EvaluationReport& report, const std::string& name) {
  for (const SolutionEvaluation& s : report.solutions)
    if (s.name == name) return &s;
  return nullptr;
}

/** Names key the JSON object and the CSV files, and the baseline must be one of them. */
void requireConsistent(const EvaluationReport& report) {
  std::set<std::string> names, file_names;
  for (const SolutionEvaluation& s : report.solutions) {
    if (!names.insert(s.name).second)
      throw std::invalid_argument("evaluation report: solution name '" + s.name +
                                  "' appears twice");
    if (!file_names.insert(errorsCsvFileName(s.name)).second)
      throw std::invalid_argument(
          "evaluation report: solution '" + s.name +
          "' maps to the same file name as another: " + errorsCsvFileName(s.name));
  }
  if (!report.baseline.empty() && !findSolution(report, report.baseline)) {
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("evaluation report: baseline '" + report.baseline +
                                "' is not one of the solutions (" + known + ")");
  }
}

/** Improvement of `solution` over the report's baseline in RMSE of `c`; NaN without one. */
double improvementOverBaseline(const EvaluationReport& report, const SolutionEvaluation& solution,
                               ErrorComponent c) {
  const SolutionEvaluation* baseline = findSolution(report, report.baseline);
  if (!baseline) return kNaN;
  return improvementPercent(baseline->stat(c).rmse, solution.stat(c).rmse);
}

void appendSolutionTable(std::ostringstream& md, const SolutionEvaluation& s) {
  md << "## " << markdownCell(s.name) << "\n\n| Position error (m) |";
  for (const ErrorComponent c : kAllComponents) md << ' ' << toString(c) << " |";
  md << "\n|---|";
  for (size_t i = 0; i < kErrorComponentCount; ++i) md << "---:|";
  md << '\n';
  using Field = double ErrorStatistics::*;
  const std::pair<const char*, Field> rows[] = {{"Min", &ErrorStatistics::min},
                                                {"Max", &ErrorStatistics::max},
                                                {"Mean", &ErrorStatistics::mean},
                                                {"STD", &ErrorStatistics::std},
                                                {"RMSE", &ErrorStatistics::rmse}};
  for (const auto& [label, field] : rows) {
    md << "| " << label << " |";
    for (const ErrorComponent c : kAllComponents)
      md << ' ' << formatFixed(s.stat(c).*field, kMarkdownDecimals) << " |";
    md << '\n';
  }
  if (s.evaluated_at == EvaluationEpochs::kReference) {
    md << "\nEpochs evaluated: " << s.epochs.size() << " of " << s.reference_epochs
       << " reference epochs, the estimate (" << s.estimate_epochs
       << " epochs) interpolated to them (" << s.outside_estimate
       << " outside the estimate or in its gaps, " << s.invalid_estimate
       << " invalid estimate epochs).\n\n";
    return;
  }
  md << "\nEpochs evaluated: " << s.epochs.size() << " of " << s.estimate_epochs << " ("
     << s.outside_reference << " outside the reference or in a gap, " << s.invalid_estimate
     << " invalid).\n\n";
}

void appendImprovementTable(std::ostringstream& md, const EvaluationReport& report) {
  md << "## Improvement over " << markdownCell(report.baseline) << "\n\n"
     << "| Solution | 2D RMSE (m) | 3D RMSE (m) | 2D improvement | 3D improvement |\n"
     << "|---|---:|---:|---:|---:|\n";
  for (const SolutionEvaluation& s : report.solutions) {
    const bool is_baseline = s.name == report.baseline;
    md << "| " << markdownCell(s.name) << " | "
       << formatFixed(s.stat(ErrorComponent::k2D).rmse, kMarkdownDecimals) << " | "
       << formatFixed(s.stat(ErrorComponent::k3D).rmse, kMarkdownDecimals) << " | "
       << (is_baseline ? "-"
                       : formatPercent(improvementOverBaseline(report, s, ErrorComponent::k2D)))
       << " | "
       << (is_baseline ? "-"
                       : formatPercent(improvementOverBaseline(report, s, ErrorComponent::k3D)))
       << " |\n";
  }
  md << "\nImprovement = (baseline RMSE - solution RMSE) / baseline RMSE.\n";
}

void appendJsonStatistics(std::ostringstream& json, const SolutionEvaluation& s) {
  json << "      \"stats\": {\n";
  for (size_t i = 0; i < kErrorComponentCount; ++i) {
    const ErrorStatistics& st = s.stats[i];
    json << "        " << jsonString(toString(kAllComponents[i]))
         << ": {\"min\": " << jsonNumber(st.min) << ", \"max\": " << jsonNumber(st.max)
         << ", \"mean\": " << jsonNumber(st.mean) << ", \"std\": " << jsonNumber(st.std)
         << ", \"rmse\": " << jsonNumber(st.rmse) << ", \"bias\": " << jsonNumber(st.bias)
         << ", \"count\": " << st.count << "}" << (i + 1 < kErrorComponentCount ? "," : "") << "\n";
  }
  json << "      },\n";
}

/** Non-finite values as `nan`, as in the trajectory CSV (printf would give "-nan" or "inf"). */
void appendCsvNumber(std::string& line, double value) {
  if (!line.empty()) line += ',';
  if (!std::isfinite(value)) {
    line += "nan";
    return;
  }
  char text[40];
  // %.6f keeps microseconds of a 1.5e9 s UTC stamp and micrometres of an error.
  std::snprintf(text, sizeof(text), "%.6f", value);
  line += text;
}

std::string errorsCsv(const SolutionEvaluation& s) {
  std::string csv = "time_s,east_m,north_m,up_m,along_m,cross_m,horizontal_m,spatial_m\n";
  for (const EpochError& e : s.epochs) {
    std::string line;
    for (const double value :
         {e.time_s, e.east_m, e.north_m, e.up_m, e.along_m, e.cross_m, e.horizontal_m, e.spatial_m})
      appendCsvNumber(line, value);
    csv += line + '\n';
  }
  return csv;
}

void writeTextFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw std::runtime_error("cannot open " + path.string() + " for writing");
  file << text;
  file.close();
  if (!file) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

std::string errorsCsvFileName(const std::string& solution_name) {
  std::string file_name = "errors_";
  for (const char c : solution_name) {
    const bool portable =
        std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
    file_name += portable ? c : '_';
  }
  return file_name + ".csv";
}

std::string reportMarkdown(const EvaluationReport& report) {
  requireConsistent(report);
  std::ostringstream md;
  md << "# " << (report.title.empty() ? "Trajectory evaluation" : report.title) << "\n\n";
  if (!report.reference_path.empty()) md << "Reference: `" << report.reference_path << "`\n\n";
  md << "Min, Max, Mean and STD are of |error|, RMSE of the signed error; errors are "
        "estimate - reference in the reference's local ENU; along/cross track on the reference "
        "course (forward and right positive).\n\n";
  md << commonEpochsMarkdown(report.common);
  for (const SolutionEvaluation& s : report.solutions) appendSolutionTable(md, s);
  if (!report.baseline.empty()) appendImprovementTable(md, report);
  return md.str();
}

std::string reportJson(const EvaluationReport& report) {
  requireConsistent(report);
  std::ostringstream json;
  json << "{\n  \"title\": " << jsonString(report.title)
       << ",\n  \"reference\": " << jsonString(report.reference_path)
       << ",\n  \"baseline\": " << (report.baseline.empty() ? "null" : jsonString(report.baseline))
       << ",\n  \"solutions\": {";
  for (size_t i = 0; i < report.solutions.size(); ++i) {
    const SolutionEvaluation& s = report.solutions[i];
    json << (i == 0 ? "\n" : ",\n") << "    " << jsonString(s.name) << ": {\n"
         << "      \"epochs\": " << s.epochs.size()
         << ",\n      \"evaluated_at\": " << jsonString(toString(s.evaluated_at))
         << ",\n      \"estimate_epochs\": " << s.estimate_epochs
         << ",\n      \"reference_epochs\": " << s.reference_epochs
         << ",\n      \"outside_reference\": " << s.outside_reference
         << ",\n      \"outside_estimate\": " << s.outside_estimate
         << ",\n      \"invalid_estimate\": " << s.invalid_estimate << ",\n";
    appendJsonStatistics(json, s);
    json << "      \"improvement_percent\": {\"2D\": "
         << jsonNumber(improvementOverBaseline(report, s, ErrorComponent::k2D))
         << ", \"3D\": " << jsonNumber(improvementOverBaseline(report, s, ErrorComponent::k3D))
         << "}\n    }";
  }
  json << (report.solutions.empty() ? "}" : "\n  }")
       << ",\n  \"common_epochs\": " << commonEpochsJson(report.common) << "\n}\n";
  return json.str();
}

void writeReport(const EvaluationReport& report, const std::string& dir) {
  requireConsistent(report);
  const std::filesystem::path out_dir(dir);
  std::error_code error, ignored;
  std::filesystem::create_directories(out_dir, error);
  if (error || !std::filesystem::is_directory(out_dir, ignored))
    throw std::runtime_error("cannot create the report directory " + dir +
                             (error ? ": " + error.message() : ""));
  writeTextFile(out_dir / "report.md", reportMarkdown(report));
  writeTextFile(out_dir / "report.json", reportJson(report));
  for (const SolutionEvaluation& s : report.solutions)
    writeTextFile(out_dir / errorsCsvFileName(s.name), errorsCsv(s));
}

}  // namespace ins_ndt_fdie
