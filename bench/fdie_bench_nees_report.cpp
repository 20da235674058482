/** @brief `bench fdie`: the position NEES table (a filter's covariance against its real error). */
#include "fdie_bench_nees_report.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <string>

namespace ins_ndt_fdie::bench {
namespace {

std::string format(const char* fmt, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), fmt, v);
  return buffer;
}

/** "mean (min .. max)" of the per-seed means, or "-". */
std::string spread(const std::vector<double>& values) {
  if (values.empty()) return "-";
  double sum = 0.0;
  for (double v : values) sum += v;
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  return format("%.2f", sum / values.size()) + " (" + format("%.2f", *low) + " .. " +
         format("%.2f", *high) + ")";
}

}  // namespace

void positionNeesTable(std::ostringstream& md, const std::vector<const RunStats*>& runs) {
  std::set<std::string> names, segments;
  for (const RunStats* r : runs)
    for (const SolutionStats& s : r->solutions)
      if (s.position_nees.count > 0) {
        names.insert(s.name);
        for (const auto& [label, n] : s.position_nees_by_segment) segments.insert(label);
      }
  if (names.empty()) return;
  md << "\nPosition NEES of the solutions' own covariance against the truth (mean over the "
        "epochs of a seed; spread over seeds). 3 dof: consistent at 3, the 95 % band of one "
        "seed's mean in brackets (first seed); 2 dof horizontal: consistent at 2\n\n"
     << "| solution | 3-dof NEES | band (first seed) | epochs > chi2_3(0.975) [%] | "
        "2-dof horizontal NEES |";
  for (const std::string& segment : segments) md << " " << segment << " |";
  md << "\n|---|---|---|---|---|";
  for (size_t i = 0; i < segments.size(); ++i) md << "---|";
  md << "\n";
  for (const std::string& name : names) {
    std::vector<double> spatial, above, horizontal;
    std::map<std::string, std::vector<double>> by_segment;
    std::string band = "-";
    for (const RunStats* r : runs) {
      const SolutionStats* s = r->solution(name);
      if (!s || s->position_nees.count == 0) continue;
      if (band == "-")
        band = format("%.2f", s->position_nees.band_low) + " .. " +
               format("%.2f", s->position_nees.band_high);
      spatial.push_back(s->position_nees.mean);
      above.push_back(100.0 * s->position_nees.above_975);
      horizontal.push_back(s->horizontal_nees.mean);
      for (const auto& [label, n] : s->position_nees_by_segment)
        if (n.count > 0) by_segment[label].push_back(n.mean);
    }
    md << "| " << name << " | " << spread(spatial) << " | " << band << " | " << spread(above)
       << " | " << spread(horizontal) << " |";
    for (const std::string& segment : segments) md << " " << spread(by_segment[segment]) << " |";
    md << "\n";
  }
}

}  // namespace ins_ndt_fdie::bench
