/** @brief Per-scan statistics of `bench ndt_sim` and their Markdown / JSON forms. */
#include "ndt_sim_report.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace ins_ndt_fdie {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
const char* kStages[] = {"deskew", "roi",           "voxel", "selection",
                         "match",  "window_update", "total", "total_cpu"};

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char text[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(text, sizeof(text), fmt, args);
  va_end(args);
  return text;
}

double stageMs(const ScanMatch& m, const std::string& stage) {
  if (stage == "deskew") return m.deskew_ms;
  if (stage == "roi") return m.roi_ms;
  if (stage == "voxel") return m.voxel_ms;
  if (stage == "selection") return m.selection_ms;
  if (stage == "match") return m.match_ms;
  if (stage == "window_update") return m.window_update_ms;
  if (stage == "total_cpu") return m.total_cpu_ms;
  return m.total_ms;
}

/** Error of the motion between two scans: (truth step)^-1 (estimated step). */
Eigen::Isometry3d relativeError(const SimScanRecord& a, const SimScanRecord& b) {
  const Eigen::Isometry3d truth = a.truth_body_in_world.inverse() * b.truth_body_in_world;
  const Eigen::Isometry3d estimate = a.match.body_in_map.inverse() * b.match.body_in_map;
  return truth.inverse() * estimate;
}

std::string spreadJson(const Spread& s) {
  return format("{\"median\": %.6g, \"p90\": %.6g, \"max\": %.6g, \"count\": %zu}", s.median, s.p90,
                s.max, s.count);
}

}  // namespace

Spread spreadOf(std::vector<double> values) {
  Spread s;
  s.count = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.median = values[values.size() / 2];
  s.p90 = values[std::min(values.size() - 1, values.size() * 9 / 10)];
  s.max = values.back();
  return s;
}

SimPipelineStats scanStatistics(const std::vector<SimScanRecord>& records) {
  SimPipelineStats stats;
  stats.scans = records.size();
  std::map<std::string, std::vector<double>> stage_times;
  std::vector<double> pure, idm, points_in, points_used, iterations, rel_t, rel_r;
  std::map<std::string, std::vector<double>> segment_rel;
  for (size_t i = 0; i < records.size(); ++i) {
    const SimScanRecord& r = records[i];
    const ScanMatch& m = r.match;
    SegmentStats& segment = stats.segments[r.segment];
    ++segment.scans;
    ++stats.reasons[m.reason];
    if (i > 0) {
      stats.drive_m +=
          (r.truth_body_in_world.translation() - records[i - 1].truth_body_in_world.translation())
              .norm();
    }
    if (!m.matched) continue;
    ++stats.matched;
    stats.converged += m.converged;
    stats.idm += m.used_idm;
    segment.converged += m.converged;
    segment.idm += m.used_idm;
    for (const char* stage : kStages) stage_times[stage].push_back(stageMs(m, stage));
    (m.used_idm ? idm : pure).push_back(m.total_ms);
    points_in.push_back(m.points_in);
    points_used.push_back(m.points_used);
    iterations.push_back(m.iterations);
    if (i > 0) {
      const Eigen::Isometry3d e = relativeError(records[i - 1], r);
      rel_t.push_back(100.0 * e.translation().norm());
      rel_r.push_back(Eigen::AngleAxisd(e.linear()).angle() * kRadToDeg);
      segment_rel[r.segment].push_back(rel_t.back());
    }
  }
  for (const auto& [stage, times] : stage_times) stats.cost_ms[stage] = spreadOf(times);
  stats.total_pure_ms = spreadOf(pure);
  stats.total_idm_ms = spreadOf(idm);
  stats.points_in = spreadOf(points_in);
  stats.points_used = spreadOf(points_used);
  stats.iterations = spreadOf(iterations);
  stats.relative_translation_cm = spreadOf(rel_t);
  stats.relative_rotation_deg = spreadOf(rel_r);
  for (auto& [label, values] : segment_rel)
    stats.segments[label].relative_translation_cm = spreadOf(values);
  std::vector<Eigen::Isometry3d> truth, estimate;
  for (const SimScanRecord& r : records) {
    truth.push_back(r.truth_body_in_world);
    estimate.push_back(r.match.body_in_map);
  }
  stats.drift = kittiOdometryDrift(truth, estimate);
  if (!records.empty()) stats.drive_s = records.back().match.t - records.front().match.t;
  return stats;
}

std::string simBenchMarkdown(const SimBenchReport& report) {
  std::ostringstream md;
  md << "## bench ndt_sim: " << report.scenario << "\n\n";
  md << format(
      "VLP-16 at %.2f deg azimuth, %.1f s simulated, %.0f returns per scan (mean); "
      "load average %.2f at the end\n\n",
      report.azimuth_step_deg, report.duration_s, report.mean_points_per_scan,
      report.load_average_1min);
  md << "| per-scan cost [ms] (median / p90) | ";
  for (const auto& run : report.runs) md << run.pipeline << " (" << run.threads << " thr) | ";
  md << "\n|---|";
  for (size_t i = 0; i < report.runs.size(); ++i) md << "---|";
  md << "\n";
  for (const char* stage : kStages) {
    md << "| " << stage << " | ";
    for (const auto& run : report.runs) {
      const auto it = run.cost_ms.find(stage);
      const Spread s = it == run.cost_ms.end() ? Spread() : it->second;
      md << format("%.2f / %.2f", s.median, s.p90) << " | ";
    }
    md << "\n";
  }
  auto row = [&](const char* name, auto value) {
    md << "| " << name << " | ";
    for (const auto& run : report.runs) md << value(run) << " | ";
    md << "\n";
  };
  row("total, pure NDT scans", [](const SimPipelineStats& r) {
    return format("%.2f / %.2f (%zu)", r.total_pure_ms.median, r.total_pure_ms.p90,
                  r.total_pure_ms.count);
  });
  row("total, IDM-NDT scans", [](const SimPipelineStats& r) {
    return format("%.2f / %.2f (%zu)", r.total_idm_ms.median, r.total_idm_ms.p90,
                  r.total_idm_ms.count);
  });
  row("points in / used (median)", [](const SimPipelineStats& r) {
    return format("%.0f / %.0f", r.points_in.median, r.points_used.median);
  });
  row("iterations (median / p90)", [](const SimPipelineStats& r) {
    return format("%.0f / %.0f", r.iterations.median, r.iterations.p90);
  });
  md << "\n| accuracy vs truth | ";
  for (const auto& run : report.runs) md << run.pipeline << " | ";
  md << "\n|---|";
  for (size_t i = 0; i < report.runs.size(); ++i) md << "---|";
  md << "\n";
  row("scans / matched / converged", [](const SimPipelineStats& r) {
    return format("%zu / %zu / %zu", r.scans, r.matched, r.converged);
  });
  row("drive [s, m]",
      [](const SimPipelineStats& r) { return format("%.1f s, %.0f m", r.drive_s, r.drive_m); });
  row("scan-to-scan error [cm] (median / p90)", [](const SimPipelineStats& r) {
    return format("%.2f / %.2f", r.relative_translation_cm.median, r.relative_translation_cm.p90);
  });
  row("scan-to-scan error [deg] (median / p90)", [](const SimPipelineStats& r) {
    return format("%.3f / %.3f", r.relative_rotation_deg.median, r.relative_rotation_deg.p90);
  });
  row("absolute 2D / 3D error [m] (median)", [](const SimPipelineStats& r) {
    return r.has_absolute ? format("%.3f / %.3f", r.absolute_2d_m.median, r.absolute_3d_m.median)
                          : std::string("- (own frame)");
  });
  row("absolute 2D RMSE [m]; prior's", [](const SimPipelineStats& r) {
    return r.has_absolute ? format("%.3f; %s %.3f", r.absolute_2d_rmse_m, r.prior_solution.c_str(),
                                   r.prior_2d_rmse_m)
                          : std::string("-");
  });
  row("KITTI drift [%] (segments)", [](const SimPipelineStats& r) {
    return format("%.3f (%zu)", r.drift.overall.translation_percent, r.drift.overall.segments);
  });
  row("height drift [%]",
      [](const SimPipelineStats& r) { return format("%.3f", r.drift.overall.height_percent); });
  row("rotation drift [deg/100 m]", [](const SimPipelineStats& r) {
    return format("%.4f", r.drift.overall.rotation_deg_per_100m);
  });
  for (const auto& run : report.runs) {
    md << "\n"
       << run.pipeline << ": drift by length\n\n| length [m] | segments | translation [%] "
       << "| height [%] | rotation [deg/100 m] |\n|---|---|---|---|---|\n";
    for (const DriftStatistics& d : run.drift.by_length)
      md << format("| %.0f | %zu | %.3f | %.3f | %.4f |\n", d.length_m, d.segments,
                   d.translation_percent, d.height_percent, d.rotation_deg_per_100m);
    md << "\n"
       << run.pipeline << ": per segment type\n\n| segment | scans | IDM-NDT chosen | "
       << "converged | scan-to-scan error [cm] (median) | absolute 2D [m] (median) |\n"
       << "|---|---|---|---|---|---|\n";
    for (const auto& [label, s] : run.segments)
      md << format("| %s | %zu | %zu (%.0f %%) | %zu | %.2f | %s |\n", label.c_str(), s.scans,
                   s.idm, s.scans ? 100.0 * s.idm / s.scans : 0.0, s.converged,
                   s.relative_translation_cm.median,
                   run.has_absolute ? format("%.3f", s.absolute_2d_m.median).c_str() : "-");
    md << "\nresults:";
    for (const auto& [reason, count] : run.reasons) md << " " << reason << " " << count << ";";
    md << "\n";
  }
  return md.str();
}

bool writeSimBenchJson(const SimBenchReport& report, const std::string& path) {
  std::ofstream out(path);
  out << format(
      "{\n  \"scenario\": \"%s\",\n  \"azimuth_step_deg\": %.3f,\n  \"duration_s\": "
      "%.2f,\n  \"mean_points_per_scan\": %.1f,\n  \"load_average_1min\": %.2f,\n"
      "  \"runs\": {",
      report.scenario.c_str(), report.azimuth_step_deg, report.duration_s,
      report.mean_points_per_scan, report.load_average_1min);
  for (size_t i = 0; i < report.runs.size(); ++i) {
    const SimPipelineStats& r = report.runs[i];
    out << (i ? ",\n" : "\n") << "    \"" << r.pipeline << "\": {\n";
    out << format(
        "      \"solution\": \"%s\", \"threads\": %d, \"scans\": %zu, \"matched\": "
        "%zu, \"converged\": %zu, \"idm\": %zu, \"run_wall_s\": %.2f,\n",
        r.solution.c_str(), r.threads, r.scans, r.matched, r.converged, r.idm, r.run_wall_s);
    out << "      \"cost_ms\": {";
    bool first = true;
    for (const auto& [stage, s] : r.cost_ms)
      out << (first ? "" : ", ") << "\"" << stage << "\": " << spreadJson(s), first = false;
    out << "},\n      \"total_pure_ms\": " << spreadJson(r.total_pure_ms)
        << ", \"total_idm_ms\": " << spreadJson(r.total_idm_ms) << ",\n";
    out << "      \"relative_translation_cm\": " << spreadJson(r.relative_translation_cm)
        << ", \"relative_rotation_deg\": " << spreadJson(r.relative_rotation_deg) << ",\n";
    if (r.has_absolute) {
      out << "      \"absolute_2d_m\": " << spreadJson(r.absolute_2d_m)
          << ", \"absolute_3d_m\": " << spreadJson(r.absolute_3d_m)
          << format(", \"absolute_2d_rmse_m\": %.4f, \"prior_2d_rmse_m\": %.4f,\n",
                    r.absolute_2d_rmse_m, r.prior_2d_rmse_m);
    }
    out << format(
        "      \"kitti_drift\": {\"translation_percent\": %.4f, \"height_percent\": "
        "%.4f, \"rotation_deg_per_100m\": %.5f, \"segments\": %zu},\n",
        r.drift.overall.translation_percent, r.drift.overall.height_percent,
        r.drift.overall.rotation_deg_per_100m, r.drift.overall.segments);
    out << "      \"segments\": {";
    first = true;
    for (const auto& [label, s] : r.segments) {
      out << (first ? "" : ", ")
          << format(
                 "\"%s\": {\"scans\": %zu, \"idm\": %zu, \"converged\": %zu, "
                 "\"relative_translation_cm_median\": %.4f}",
                 label.c_str(), s.scans, s.idm, s.converged, s.relative_translation_cm.median);
      first = false;
    }
    out << "}\n    }";
  }
  out << "\n  }\n}\n";
  return static_cast<bool>(out);
}

}  // namespace ins_ndt_fdie
