/** @brief Several solutions evaluated on the reference epochs they all cover (fair tables). */
#include <ins_ndt_fdie/evaluation.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>

namespace ins_ndt_fdie {
namespace {

constexpr ErrorComponent kTableComponents[] = {ErrorComponent::kEast, ErrorComponent::kNorth,
                                               ErrorComponent::kUp, ErrorComponent::k2D,
                                               ErrorComponent::k3D};

std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

std::string jsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  char text[40];
  std::snprintf(text, sizeof(text), "%.10g", value);
  return text;
}

/** `s` with only the epochs whose stamps are in `times`, statistics recomputed. */
SolutionEvaluation restrictedTo(const SolutionEvaluation& s, const std::set<double>& times) {
  SolutionEvaluation out = s;
  out.epochs.clear();
  for (const EpochError& e : s.epochs)
    if (times.count(e.time_s)) out.epochs.push_back(e);
  for (size_t c = 0; c < kErrorComponentCount; ++c)
    out.stats[c] = computeStatistics(out.epochs, static_cast<ErrorComponent>(c));
  return out;
}

/** One markdown row: RMSE of E, N, U, 2D, 3D, then max U and max 2D, then `tail`. */
std::string tableRow(const SolutionEvaluation& s, const std::string& tail) {
  std::string row = "| " + s.name + " |";
  for (const ErrorComponent c : kTableComponents) row += " " + fixed(s.stat(c).rmse, 3) + " |";
  row += " " + fixed(s.stat(ErrorComponent::kUp).max, 2) + " | " +
         fixed(s.stat(ErrorComponent::k2D).max, 2) + " |" + tail + "\n";
  return row;
}

const char* const kTableHeader = "| solution | E | N | U | 2D | 3D | max U | max 2D |";

}  // namespace

CommonEpochEvaluation evaluateOnCommonEpochs(const Trajectory& reference,
                                             const std::vector<NamedTrajectory>& estimates,
                                             const EvaluationOptions& options) {
  CommonEpochEvaluation result;
  result.reference_epochs = reference.size();
  EvaluationOptions at_reference = options;
  at_reference.epochs = EvaluationEpochs::kReference;
  std::set<double> shared;
  for (size_t i = 0; i < estimates.size(); ++i) {
    result.available.push_back(
        evaluateSolution(estimates[i].name, reference, estimates[i].trajectory, at_reference));
    std::set<double> times;
    for (const EpochError& e : result.available.back().epochs) times.insert(e.time_s);
    if (i == 0) {
      shared = std::move(times);
      continue;
    }
    std::set<double> both;
    for (const double t : times)
      if (shared.count(t)) both.insert(t);
    shared = std::move(both);
  }
  if (!estimates.empty() && shared.empty())
    throw std::runtime_error("common-epoch evaluation: the solutions share no reference epoch");
  result.common_epochs = shared.size();
  for (const SolutionEvaluation& s : result.available)
    result.common.push_back(restrictedTo(s, shared));
  return result;
}

std::string commonEpochsMarkdown(const CommonEpochEvaluation& common) {
  if (common.common_epochs == 0) return "";
  std::ostringstream md;
  md << "## All solutions on common epochs\n\n"
     << "RMSE (m) at the " << common.common_epochs << " of " << common.reference_epochs
     << " reference epochs that every solution covers (estimates interpolated to them, gaps "
        "not bridged):\n\n"
     << kTableHeader << "\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const SolutionEvaluation& s : common.common) md << tableRow(s, "");
  md << "\nEach solution at the reference epochs it covers (its availability):\n\n"
     << kTableHeader << " epochs | availability |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const SolutionEvaluation& s : common.available) {
    const double percent = common.reference_epochs > 0
                               ? 100.0 * static_cast<double>(s.epochs.size()) /
                                     static_cast<double>(common.reference_epochs)
                               : NAN;
    md << tableRow(s, " " + std::to_string(s.epochs.size()) + " | " + fixed(percent, 1) + "% |");
  }
  md << '\n';
  return md.str();
}

std::string commonEpochsJson(const CommonEpochEvaluation& common) {
  if (common.common_epochs == 0) return "null";
  std::ostringstream json;
  json << "{\"reference_epochs\": " << common.reference_epochs
       << ", \"common_epochs\": " << common.common_epochs << ", \"solutions\": {";
  for (size_t i = 0; i < common.common.size(); ++i) {
    const SolutionEvaluation& c = common.common[i];
    const SolutionEvaluation& a = common.available[i];
    json << (i == 0 ? "" : ", ") << "\"" << c.name
         << "\": {\"available_epochs\": " << a.epochs.size();
    for (const auto& [label, s] :
         {std::pair<const char*, const SolutionEvaluation*>{"common", &c}, {"available", &a}}) {
      json << ", \"" << label << "\": {";
      for (size_t k = 0; k < kErrorComponentCount; ++k) {
        const ErrorStatistics& st = s->stats[k];
        json << (k == 0 ? "" : ", ") << "\"" << toString(static_cast<ErrorComponent>(k))
             << "\": {\"rmse\": " << jsonNumber(st.rmse) << ", \"max\": " << jsonNumber(st.max)
             << "}";
      }
      json << "}";
    }
    json << "}";
  }
  json << "}}";
  return json.str();
}

}  // namespace ins_ndt_fdie
