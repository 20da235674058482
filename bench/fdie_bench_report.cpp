/** @brief `bench fdie` report: aggregates over seeds, Markdown tables and JSON. */
#include "fdie_bench_report.h"

#include "fdie_bench_nees_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace ins_ndt_fdie::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double v, const char* fmt = "%.3f") {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof(b), fmt, v);
  return b;
}

struct Spread {
  double mean = kNaN, min = kNaN, max = kNaN;
};

Spread spreadOf(const std::vector<double>& values) {
  Spread s;
  double sum = 0.0;
  size_t n = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    sum += v, ++n;
    s.min = n == 1 ? v : std::min(s.min, v);
    s.max = n == 1 ? v : std::max(s.max, v);
  }
  if (n > 0) s.mean = sum / n;
  return s;
}

std::string spreadText(const Spread& s, const char* fmt = "%.3f") {
  return num(s.mean, fmt) + " (" + num(s.min, fmt) + " .. " + num(s.max, fmt) + ")";
}

double statOf(const RunStats& r, const std::string& solution, const std::string& segment,
              ErrorComponent c, double ErrorStatistics::*field) {
  const SolutionStats* s = r.solution(solution);
  if (!s) return kNaN;
  const ComponentStats* stats = &s->all;
  if (!segment.empty()) {
    const auto it = s->by_segment.find(segment);
    if (it == s->by_segment.end()) return kNaN;
    stats = &it->second;
  }
  const ErrorStatistics& e = (*stats)[static_cast<size_t>(c)];
  return e.count == 0 ? kNaN : e.*field;
}

double rmse2d(const RunStats& r, const std::string& solution, const std::string& segment = "") {
  return statOf(r, solution, segment, ErrorComponent::k2D, &ErrorStatistics::rmse);
}

double improvement(const RunStats& r, const std::string& solution,
                   const std::string& segment = "") {
  return improvementPercent(rmse2d(r, r.baseline, segment), rmse2d(r, solution, segment));
}

std::vector<std::string> solutionNames(const std::vector<const RunStats*>& runs) {
  std::vector<std::string> names;
  for (const RunStats* r : runs)
    for (const SolutionStats& s : r->solutions)
      if (std::find(names.begin(), names.end(), s.name) == names.end()) names.push_back(s.name);
  return names;
}

std::vector<std::string> segmentNames(const std::vector<const RunStats*>& runs) {
  std::set<std::string> names;
  for (const RunStats* r : runs)
    for (const SolutionStats& s : r->solutions)
      for (const auto& [label, stats] : s.by_segment) names.insert(label);
  return {names.begin(), names.end()};
}

template <class F>
Spread over(const std::vector<const RunStats*>& runs, F value) {
  std::vector<double> v;
  for (const RunStats* r : runs) v.push_back(value(*r));
  return spreadOf(v);
}

void summaryTable(std::ostringstream& md, const std::vector<const RunStats*>& runs) {
  const std::string baseline = runs.front()->baseline;
  md << "| solution | 2D RMSE [m] mean (min .. max) | 3D RMSE [m] mean | max 2D error [m] "
        "(worst seed) | 2D improvement vs "
     << baseline << " [%] mean (min .. max) | seeds worse |\n"
     << "|---|---|---|---|---|---|\n";
  for (const std::string& name : solutionNames(runs)) {
    int worse = 0;
    for (const RunStats* r : runs) worse += improvement(*r, name) < 0.0;
    md << "| " << name << " | " << spreadText(over(runs, [&](auto& r) { return rmse2d(r, name); }))
       << " | "
       << num(over(runs,
                   [&](auto& r) {
                     return statOf(r, name, "", ErrorComponent::k3D, &ErrorStatistics::rmse);
                   })
                  .mean)
       << " | "
       << num(over(runs,
                   [&](auto& r) {
                     return statOf(r, name, "", ErrorComponent::k2D, &ErrorStatistics::max);
                   })
                  .max)
       << " | " << spreadText(over(runs, [&](auto& r) { return improvement(r, name); }), "%.1f")
       << " | " << worse << " of " << runs.size() << " |\n";
  }
  md << "\n";
}

void paperTables(std::ostringstream& md, const std::vector<const RunStats*>& runs) {
  md << "Tables 4-6 layout (mean over seeds; Max: the largest over seeds) [m]\n\n"
     << "| solution | component | Min | Max | Mean | STD | RMSE |\n|---|---|---|---|---|---|---|\n";
  for (const std::string& name : solutionNames(runs)) {
    for (size_t c = 0; c < kErrorComponentCount; ++c) {
      const auto component = static_cast<ErrorComponent>(c);
      auto mean = [&](double ErrorStatistics::*f) {
        return over(runs, [&](auto& r) { return statOf(r, name, "", component, f); });
      };
      md << "| " << name << " | " << toString(component) << " | "
         << num(mean(&ErrorStatistics::min).mean) << " | " << num(mean(&ErrorStatistics::max).max)
         << " | " << num(mean(&ErrorStatistics::mean).mean) << " | "
         << num(mean(&ErrorStatistics::std).mean) << " | " << num(mean(&ErrorStatistics::rmse).mean)
         << " |\n";
    }
  }
  md << "\n";
}

void segmentTable(std::ostringstream& md, const std::vector<const RunStats*>& runs) {
  const std::vector<std::string> names = solutionNames(runs);
  md << "2D RMSE per segment type [m] (mean over seeds); improvement vs " << runs.front()->baseline
     << " [%] in brackets\n\n| segment |";
  for (const auto& n : names) md << " " << n << " |";
  md << "\n|---|";
  for (size_t i = 0; i < names.size(); ++i) md << "---|";
  md << "\n";
  for (const std::string& segment : segmentNames(runs)) {
    md << "| " << segment << " |";
    for (const auto& n : names)
      md << " " << num(over(runs, [&](auto& r) { return rmse2d(r, n, segment); }).mean) << " ("
         << num(over(runs, [&](auto& r) { return improvement(r, n, segment); }).mean, "%.0f")
         << ") |";
    md << "\n";
  }
  md << "\n";
}

void seedTable(std::ostringstream& md, const std::vector<const RunStats*>& runs) {
  const std::vector<std::string> names = solutionNames(runs);
  md << "Per seed: 2D RMSE [m] (improvement vs " << runs.front()->baseline << " [%])\n\n"
     << "| scenario | seed | wall [s] |";
  for (const auto& n : names) md << " " << n << " |";
  md << "\n|---|---|---|";
  for (size_t i = 0; i < names.size(); ++i) md << "---|";
  md << "\n";
  for (const RunStats* r : runs) {
    md << "| " << r->scenario << " | " << r->seed << " | " << num(r->wall_s, "%.0f") << " |";
    for (const auto& n : names)
      md << " " << num(rmse2d(*r, n)) << " (" << num(improvement(*r, n), "%.1f") << ") |";
    md << "\n";
  }
  md << "\n";
}

std::string percent(size_t part, size_t whole) {
  return whole == 0 ? "-" : num(100.0 * part / whole, "%.1f");
}

void fdeTables(std::ostringstream& md, const std::vector<const RunStats*>& runs) {
  std::map<std::string, FdeStats> total;
  for (const RunStats* r : runs)
    for (const auto& [name, f] : r->fde) {
      FdeStats& t = total[name];
      t.scans += f.scans, t.accepted += f.accepted, t.chose_ndt += f.chose_ndt;
      t.chose_ins += f.chose_ins, t.chose_none += f.chose_none;
      t.false_accepts += f.false_accepts;
      for (const auto& [k, v] : f.reasons) t.reasons[k] += v;
      for (const auto& [k, v] : f.accepted_by_segment) {
        t.accepted_by_segment[k].first += v.first;
        t.accepted_by_segment[k].second += v.second;
      }
    }
  if (total.empty()) return;
  md << "FDE (all seeds): accepted = not excluded (fed back); false accept = accepted with the "
        "NDT position error beyond 3 sigma of its covariance (3-dof NEES > 14.16)\n\n"
     << "| FDE | scans | accepted [%] | output NDT [%] | output INS/GNSS [%] | none | false "
        "accepts [% of accepted] | reasons |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, t] : total) {
    std::string reasons;
    for (const auto& [k, v] : t.reasons) reasons += k + " " + std::to_string(v) + ", ";
    md << "| " << name << " | " << t.scans << " | " << percent(t.accepted, t.scans) << " | "
       << percent(t.chose_ndt, t.scans) << " | " << percent(t.chose_ins, t.scans) << " | "
       << t.chose_none << " | " << t.false_accepts << " (" << percent(t.false_accepts, t.accepted)
       << ") | " << reasons.substr(0, reasons.size() >= 2 ? reasons.size() - 2 : 0) << " |\n";
  }
  md << "\nFDE accept rate per segment type [%]\n\n| segment |";
  for (const auto& [name, t] : total) md << " " << name << " |";
  md << "\n|---|";
  for (size_t i = 0; i < total.size(); ++i) md << "---|";
  md << "\n";
  std::set<std::string> segments;
  for (const auto& [name, t] : total)
    for (const auto& [k, v] : t.accepted_by_segment) segments.insert(k);
  for (const std::string& segment : segments) {
    md << "| " << segment << " |";
    for (const auto& [name, t] : total) {
      const auto it = t.accepted_by_segment.find(segment);
      md << " "
         << (it == t.accepted_by_segment.end() ? "-" : percent(it->second.first, it->second.second))
         << " |";
    }
    md << "\n";
  }
  md << "\n";
}

std::string neesText(const NeesStats& n) {
  if (n.count == 0) return "-";
  return num(n.mean, "%.2f") + " [" + num(n.band_low, "%.2f") + ", " + num(n.band_high, "%.2f") +
         "]" + (n.inBand() ? " in" : " out");
}

void matcherTables(std::ostringstream& md, const std::vector<const RunStats*>& runs) {
  if (runs.front()->matchers.empty()) return;
  md << "NDT matchers (first seed's NEES; FDI branch counts summed over seeds). Pose NEES: "
        "ScanMatch::covariance against the position error vs truth (3 dof, mean [95 % band of the "
        "mean]); relative NEES: registration_covariance against the scan-to-scan translation "
        "error (3 dof), with the std scale that would make it consistent\n\n"
     << "| matcher | converged | pose NEES | > chi2(0.975) [%] | relative NEES | relative std "
        "scale | scan-to-scan median [cm] | U RMSE [m] mean (max over seeds) | FDI branches |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  const RunStats& first = *runs.front();
  for (const MatcherStats& m : first.matchers) {
    std::map<std::string, size_t> branches;
    for (const RunStats* r : runs)
      for (const MatcherStats& o : r->matchers)
        if (o.name == m.name)
          for (const auto& [k, v] : o.fdi_branches) branches[k] += v;
    std::string text;
    for (const auto& [k, v] : branches) text += k + " " + std::to_string(v) + ", ";
    const Spread up = over(runs, [&](auto& r) {
      return statOf(r, m.name, "", ErrorComponent::kUp, &ErrorStatistics::rmse);
    });
    md << "| " << m.name << " | " << m.converged << " / " << m.scans << " | "
       << neesText(m.pose_nees) << " | " << num(100.0 * m.pose_nees.above_975, "%.1f") << " | "
       << neesText(m.relative_nees) << " | " << num(m.relative_scale, "%.2f") << " | "
       << num(100.0 * m.relative_error_median_m, "%.2f") << " | " << num(up.mean) << " ("
       << num(up.max) << ") | " << text.substr(0, text.size() >= 2 ? text.size() - 2 : 0) << " |\n";
  }
  md << "\nPose NEES per segment type (first seed)\n\n| segment |";
  for (const MatcherStats& m : first.matchers) md << " " << m.name << " |";
  md << "\n|---|";
  for (size_t i = 0; i < first.matchers.size(); ++i) md << "---|";
  md << "\n";
  for (const std::string& segment : segmentNames(runs)) {
    md << "| " << segment << " |";
    for (const MatcherStats& m : first.matchers) {
      const auto it = m.pose_nees_by_segment.find(segment);
      md << " " << (it == m.pose_nees_by_segment.end() ? "-" : neesText(it->second)) << " |";
    }
    md << "\n";
  }
  md << "\n";
}

std::map<std::string, std::vector<const RunStats*>> byPipeline(const FdieBenchReport& report) {
  std::map<std::string, std::vector<const RunStats*>> out;
  for (const RunStats& r : report.runs) out[r.pipeline].push_back(&r);
  return out;
}

}  // namespace

std::string fdieBenchMarkdown(const FdieBenchReport& report) {
  std::ostringstream md;
  for (const auto& [pipeline, runs] : byPipeline(report)) {
    std::set<std::string> scenarios;
    std::string seeds;
    for (const RunStats* r : runs)
      scenarios.insert(r->scenario), seeds += std::to_string(r->seed) + " ";
    md << "## bench fdie: " << pipeline << "\n\n";
    md << "Scenarios:";
    for (const auto& s : scenarios) md << " " << s;
    md << "; " << runs.size() << " runs, seeds " << seeds << "; drive "
       << num(runs.front()->drive_s, "%.1f") << " s; baseline " << runs.front()->baseline << "\n\n";
    summaryTable(md, runs);
    segmentTable(md, runs);
    fdeTables(md, runs);
    matcherTables(md, runs);
    positionNeesTable(md, runs);
    seedTable(md, runs);
    paperTables(md, runs);
  }
  return md.str();
}

namespace {

std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof(b), "%.6g", v);
  return b;
}

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}

void componentJson(std::ostringstream& j, const ComponentStats& stats) {
  j << "{";
  for (size_t c = 0; c < kErrorComponentCount; ++c) {
    const ErrorStatistics& e = stats[c];
    j << (c ? "," : "") << jsonString(toString(static_cast<ErrorComponent>(c)))
      << ":{\"min\":" << jsonNumber(e.min) << ",\"max\":" << jsonNumber(e.max)
      << ",\"mean\":" << jsonNumber(e.mean) << ",\"std\":" << jsonNumber(e.std)
      << ",\"rmse\":" << jsonNumber(e.rmse) << ",\"count\":" << e.count << "}";
  }
  j << "}";
}

void neesJson(std::ostringstream& j, const NeesStats& n) {
  j << "{\"count\":" << n.count << ",\"dof\":" << n.dof << ",\"mean\":" << jsonNumber(n.mean)
    << ",\"band\":[" << jsonNumber(n.band_low) << "," << jsonNumber(n.band_high)
    << "],\"in_band\":" << (n.inBand() ? "true" : "false")
    << ",\"share_above_chi2_975\":" << jsonNumber(n.above_975) << "}";
}

template <class Map, class F>
void mapJson(std::ostringstream& j, const Map& m, F value) {
  j << "{";
  bool first = true;
  for (const auto& [k, v] : m) {
    j << (first ? "" : ",") << jsonString(k) << ":";
    value(v);
    first = false;
  }
  j << "}";
}

void runJson(std::ostringstream& j, const RunStats& r) {
  j << "{\"pipeline\":" << jsonString(r.pipeline) << ",\"scenario\":" << jsonString(r.scenario)
    << ",\"seed\":" << r.seed << ",\"baseline\":" << jsonString(r.baseline)
    << ",\"drive_s\":" << jsonNumber(r.drive_s) << ",\"wall_s\":" << jsonNumber(r.wall_s)
    << ",\"solutions\":{";
  for (size_t i = 0; i < r.solutions.size(); ++i) {
    const SolutionStats& s = r.solutions[i];
    j << (i ? "," : "") << jsonString(s.name)
      << ":{\"improvement_2d_percent\":" << jsonNumber(improvement(r, s.name)) << ",\"all\":";
    componentJson(j, s.all);
    j << ",\"by_segment\":";
    mapJson(j, s.by_segment, [&](const ComponentStats& c) { componentJson(j, c); });
    if (s.position_nees.count > 0) {
      j << ",\"position_nees\":";
      neesJson(j, s.position_nees);
      j << ",\"horizontal_nees\":";
      neesJson(j, s.horizontal_nees);
      j << ",\"position_nees_by_segment\":";
      mapJson(j, s.position_nees_by_segment, [&](const NeesStats& n) { neesJson(j, n); });
    }
    j << "}";
  }
  j << "},\"matchers\":{";
  for (size_t i = 0; i < r.matchers.size(); ++i) {
    const MatcherStats& m = r.matchers[i];
    j << (i ? "," : "") << jsonString(m.name) << ":{\"scans\":" << m.scans
      << ",\"converged\":" << m.converged << ",\"pose_nees\":";
    neesJson(j, m.pose_nees);
    j << ",\"pose_nees_by_segment\":";
    mapJson(j, m.pose_nees_by_segment, [&](const NeesStats& n) { neesJson(j, n); });
    j << ",\"relative_nees\":";
    neesJson(j, m.relative_nees);
    j << ",\"relative_std_scale\":" << jsonNumber(m.relative_scale)
      << ",\"relative_error_median_m\":" << jsonNumber(m.relative_error_median_m)
      << ",\"fdi_branches\":";
    mapJson(j, m.fdi_branches, [&](size_t v) { j << v; });
    j << "}";
  }
  j << "},\"fde\":";
  mapJson(j, r.fde, [&](const FdeStats& f) {
    j << "{\"scans\":" << f.scans << ",\"accepted\":" << f.accepted
      << ",\"chose_ndt\":" << f.chose_ndt << ",\"chose_ins\":" << f.chose_ins
      << ",\"chose_none\":" << f.chose_none << ",\"false_accepts\":" << f.false_accepts
      << ",\"reasons\":";
    mapJson(j, f.reasons, [&](size_t v) { j << v; });
    j << ",\"accepted_by_segment\":";
    mapJson(j, f.accepted_by_segment, [&](const std::pair<size_t, size_t>& v) {
      j << "[" << v.first << "," << v.second << "]";
    });
    j << "}";
  });
  j << "}";
}

}  // namespace

std::string fdieBenchJson(const FdieBenchReport& report) {
  std::ostringstream j;
  j << "{\"pipelines\":{";
  bool first_pipeline = true;
  for (const auto& [pipeline, runs] : byPipeline(report)) {
    j << (first_pipeline ? "" : ",") << jsonString(pipeline) << ":{\"summary\":{";
    first_pipeline = false;
    bool first = true;
    for (const std::string& name : solutionNames(runs)) {
      const Spread rmse = over(runs, [&](auto& r) { return rmse2d(r, name); });
      const Spread gain = over(runs, [&](auto& r) { return improvement(r, name); });
      const Spread max2d = over(runs, [&](auto& r) {
        return statOf(r, name, "", ErrorComponent::k2D, &ErrorStatistics::max);
      });
      j << (first ? "" : ",") << jsonString(name)
        << ":{\"rmse_2d_m\":{\"mean\":" << jsonNumber(rmse.mean)
        << ",\"min\":" << jsonNumber(rmse.min) << ",\"max\":" << jsonNumber(rmse.max)
        << "},\"improvement_2d_percent\":{\"mean\":" << jsonNumber(gain.mean)
        << ",\"min\":" << jsonNumber(gain.min) << ",\"max\":" << jsonNumber(gain.max)
        << "},\"max_2d_error_m\":" << jsonNumber(max2d.max) << "}";
      first = false;
    }
    j << "},\"runs\":[";
    for (size_t i = 0; i < runs.size(); ++i) {
      if (i) j << ",";
      runJson(j, *runs[i]);
    }
    j << "]}";
  }
  j << "}}\n";
  return j.str();
}

void writeReport(const FdieBenchReport& report, const std::string& md_path,
                 const std::string& json_path) {
  const auto write = [](const std::string& path, const std::string& text) {
    if (path.empty()) return;
    std::ofstream out(path);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + path);
  };
  write(md_path, fdieBenchMarkdown(report));
  write(json_path, fdieBenchJson(report));
}

}  // namespace ins_ndt_fdie::bench
