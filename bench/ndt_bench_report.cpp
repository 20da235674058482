/** @brief Markdown table and JSON file of the NDT benchmark. */
#include "ndt_bench_report.h"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace ins_ndt_fdie {
namespace {

const MethodStats* find(const BenchReport& report, const std::string& name, int threads) {
  for (const MethodStats& m : report.methods)
    if (m.name == name && m.threads == threads) return &m;
  return nullptr;
}

std::string number(double value) {
  return std::isfinite(value) ? format("%.6g", value) : std::string("null");
}

std::string methodJson(const MethodStats& m, const BenchReport& report) {
  std::ostringstream out;
  out << "{\"translation_error_m\": " << number(m.translation_error_m)
      << ", \"rotation_error_deg\": " << number(m.rotation_error_deg)
      << ", \"median_ms\": " << number(m.median_ms)
      << ", \"median_cpu_ms\": " << number(m.median_cpu_ms) << ", \"iterations\": " << m.iterations
      << ", \"ms_per_iteration\": " << number(m.median_ms / std::max(1, m.iterations))
      << ", \"converged\": " << (m.converged ? "true" : "false") << ", \"reason\": \"" << m.reason
      << "\", \"threads\": " << m.threads;
  if (const MethodStats* pcl = find(report, "pcl_ndt", 1)) {
    out << ", \"pcl_time_ratio\": " << number(pcl->median_ms / m.median_ms)
        << ", \"pcl_cpu_ratio\": " << number(pcl->median_cpu_ms / m.median_cpu_ms);
  }
  if (m.name == "ins_ndt_fdie" || m.name == "ins_ndt_fdie_og4") {
    if (const MethodStats* two = find(report, m.name, 2)) {
      out << ", \"median_ms_2_threads\": " << number(two->median_ms);
    }
  }
  out << "}";
  return out.str();
}

std::string basinJson(const BasinStats& b) {
  std::ostringstream out;
  out << "{";
  for (size_t i = 0; i < b.groups.size(); ++i) {
    const BasinStats::Group& g = b.groups[i];
    out << (i ? ", " : "") << "\"" << g.name << "\": {\"successes\": " << g.successes
        << ", \"total\": " << g.total << ", \"false_accepts\": " << g.false_accepts << "}";
  }
  return out.str() + "}";
}

}  // namespace

void BasinStats::add(const std::string& group, bool success, bool converged) {
  if (groups.empty() || groups.back().name != group) {
    groups.push_back(Group());
    groups.back().name = group;
  }
  Group& g = groups.back();
  ++g.total;
  g.successes += success;
  g.false_accepts += converged && !success;
}

std::string format(const char* fmt, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), fmt, value);
  return text;
}

std::string markdownReport(const BenchReport& r) {
  std::ostringstream out;
  out << "## bench ndt: " << r.options.source_pcd << " -> " << r.options.target_pcd << "\n\n"
      << "voxel " << r.options.voxel_m << " m: target " << r.target_points << ", source "
      << r.source_points << " points; resolution " << r.options.resolution_m << " m, "
      << r.options.neighbour_search << "; pcl epsilon " << r.options.pcl_epsilon << ", step "
      << r.options.pcl_step_m << " m (pcl_ndt_default_step: 0.1 m); load average "
      << format("%.2f", r.load_before) << " before, " << format("%.2f", r.load_after)
      << " after the timing runs\n\n"
      << "ins_ndt_fdie*: as NdtMatcher registers by default (the selection rule's ground points "
         "height-only); _all_full: every point in full; _og4: plus one Newton step on 4 "
         "overlapping grids (option overlapping_grids); _idm: IDM-NDT 4 -> 2 -> 1 m. Iterations "
         "include the sparse start's (every 4th point) and, for _idm, all levels.\n\n"
      << "| method | threads | t error [m] | r error [deg] | median [ms] | CPU [ms] | iterations | "
         "ms/iteration | result | pcl time / ours (wall, CPU) |\n"
         "|---|---|---|---|---|---|---|---|---|---|\n";
  const MethodStats* pcl = find(r, "pcl_ndt", 1);
  for (const MethodStats& m : r.methods) {
    out << "| " << m.name << " | " << m.threads << " | " << format("%.4f", m.translation_error_m)
        << " | " << format("%.4f", m.rotation_error_deg) << " | " << format("%.2f", m.median_ms)
        << " | " << format("%.2f", m.median_cpu_ms) << " | " << m.iterations << " | "
        << format("%.2f", m.median_ms / std::max(1, m.iterations)) << " | " << m.reason << " | "
        << (pcl ? format("%.1f", pcl->median_ms / m.median_ms) + ", " +
                      format("%.1f", pcl->median_cpu_ms / m.median_cpu_ms)
                : std::string("-"))
        << " |\n";
  }
  out << "\nbuild: our map " << format("%.2f", r.map_build_ms) << " ms (IDM window, 3 levels "
      << format("%.2f", r.window_build_ms) << " ms), pcl setInputTarget "
      << format("%.2f", r.pcl_target_ms) << " ms; voxel filter "
      << format("%.2f", r.voxel_filter_ms) << " ms per scan\n\nselection rule on the source ("
      << format("%.2f", r.analysis_ms) << " ms): " << r.analysis.reason << "\n";
  out << "\n| step vs 5-scan window (1 thread) | points | registration | median [ms] | CPU [ms] | "
         "filter | selection | align | window update |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const StepStats& st : r.steps) {
    out << "| source voxel " << st.source_voxel_m << " m | " << st.points << " | "
        << (st.used_idm ? "IDM-NDT" : "pure NDT") << ", " << st.reason << " | "
        << format("%.2f", st.median_ms) << " | " << format("%.2f", st.median_cpu_ms) << " | "
        << format("%.2f", st.filter_ms) << " | " << format("%.2f", st.analysis_ms) << " | "
        << format("%.2f", st.align_ms) << " | " << format("%.2f", st.window_update_ms) << " |\n";
  }
  if (!r.basins.empty()) {
    out << "\n| basin (success < 0.1 m, < 0.5 deg) |";
    for (const BasinStats& b : r.basins) out << " " << b.name << " |";
    out << "\n|---|";
    for (size_t i = 0; i < r.basins.size(); ++i) out << "---|";
    out << "\n";
    for (size_t g = 0; g < r.basins.front().groups.size(); ++g) {
      out << "| " << r.basins.front().groups[g].name << " |";
      for (const BasinStats& b : r.basins) {
        const BasinStats::Group& group = b.groups[g];
        out << " " << group.successes << "/" << group.total;
        if (group.false_accepts) out << " (" << group.false_accepts << " false accepts)";
        out << " |";
      }
      out << "\n";
    }
  }
  return out.str();
}

bool writeJsonReport(const BenchReport& r, const std::string& path) {
  std::ofstream out(path);
  if (!out) return false;
  out << "{\n  \"dataset\": {\"target\": \"" << r.options.target_pcd << "\", \"source\": \""
      << r.options.source_pcd << "\", \"reference\": \"" << r.options.reference_txt
      << "\", \"target_points\": " << r.target_points << ", \"source_points\": " << r.source_points
      << "},\n  \"settings\": {\"voxel_m\": " << r.options.voxel_m
      << ", \"resolution_m\": " << r.options.resolution_m << ", \"neighbour_search\": \""
      << r.options.neighbour_search << "\", \"pcl_epsilon\": " << r.options.pcl_epsilon
      << ", \"pcl_step_m\": " << r.options.pcl_step_m << ", \"repeats\": " << r.options.repeats
      << ", \"load_before\": " << number(r.load_before)
      << ", \"load_after\": " << number(r.load_after) << "},\n  \"methods\": {";
  const char* names[] = {"ins_ndt_fdie",
                         "ins_ndt_fdie_idm",
                         "ins_ndt_fdie_all_full",
                         "ins_ndt_fdie_all_full_idm",
                         "ins_ndt_fdie_og4",
                         "ins_ndt_fdie_og4_idm",
                         "pcl_ndt",
                         "pcl_ndt_default_step"};
  for (int i = 0; i < 8; ++i) {
    if (const MethodStats* m = find(r, names[i], 1)) {
      out << (i ? ",\n    \"" : "\n    \"") << names[i] << "\": " << methodJson(*m, r);
    }
  }
  const MethodStats* ours = find(r, "ins_ndt_fdie", 1);
  const MethodStats* pcl = find(r, "pcl_ndt", 1);
  out << "\n  },\n  \"speedup_vs_pcl_1_thread\": "
      << number(ours && pcl ? pcl->median_ms / ours->median_ms : NAN)
      << ",\n  \"speedup_vs_pcl_1_thread_cpu\": "
      << number(ours && pcl ? pcl->median_cpu_ms / ours->median_cpu_ms : NAN)
      << ",\n  \"build_ms\": {\"ours_map\": " << number(r.map_build_ms)
      << ", \"ours_idm_window\": " << number(r.window_build_ms)
      << ", \"pcl_set_input_target\": " << number(r.pcl_target_ms)
      << ", \"voxel_filter_per_scan\": " << number(r.voxel_filter_ms) << "},\n"
      << "  \"selection_rule\": {\"use_idm\": " << (r.analysis.use_idm ? "true" : "false")
      << ", \"cluster_count\": " << r.analysis.cluster_count
      << ", \"along_track_share\": " << number(r.analysis.along_track_share)
      << ", \"ms\": " << number(r.analysis_ms) << "},\n  \"steps\": [";
  for (size_t i = 0; i < r.steps.size(); ++i) {
    const StepStats& st = r.steps[i];
    out << (i ? ",\n    " : "\n    ") << "{\"source_voxel_m\": " << number(st.source_voxel_m)
        << ", \"points\": " << st.points << ", \"used_idm\": " << (st.used_idm ? "true" : "false")
        << ", \"reason\": \"" << st.reason << "\", \"median_ms\": " << number(st.median_ms)
        << ", \"median_cpu_ms\": " << number(st.median_cpu_ms)
        << ", \"filter_ms\": " << number(st.filter_ms)
        << ", \"selection_ms\": " << number(st.analysis_ms)
        << ", \"align_ms\": " << number(st.align_ms)
        << ", \"window_update_ms\": " << number(st.window_update_ms) << "}";
  }
  out << "\n  ],\n  \"basin\": {";
  for (size_t i = 0; i < r.basins.size(); ++i) {
    out << (i ? ",\n    \"" : "\n    \"") << r.basins[i].name << "\": " << basinJson(r.basins[i]);
  }
  out << "\n  }\n}\n";
  return static_cast<bool>(out);
}

}  // namespace ins_ndt_fdie
