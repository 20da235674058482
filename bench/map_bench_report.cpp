/** @brief `ins_ndt_fdie bench map`: Markdown and JSON of the dynamic-map benchmark. */
#include "map_bench.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace ins_ndt_fdie {

Quantiles quantilesOf(std::vector<double> values) {
  Quantiles q;
  q.count = values.size();
  if (values.empty()) return q;
  std::sort(values.begin(), values.end());
  const auto at = [&](double f) {
    return values[std::min(values.size() - 1, size_t(f * values.size()))];
  };
  q.median = at(0.5), q.p90 = at(0.9), q.max = values.back();
  return q;
}

namespace {

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer), fmt, a, b, c);
  return buffer;
}

std::string quantilesJson(const Quantiles& q) {
  std::ostringstream s;
  s << "{\"median\": " << q.median << ", \"p90\": " << q.p90 << ", \"max\": " << q.max
    << ", \"count\": " << q.count << "}";
  return s.str();
}

/** A row of the timing table: CPU quantiles (median, p90, max), wall median and p90; "-" for
 *  what was not measured. */
std::string timingRow(const char* step, const Quantiles* cpu, const Quantiles* wall) {
  std::ostringstream row;
  row << "| " << step << " | "
      << (cpu ? format("%.2f | %.2f | %.2f", cpu->median, cpu->p90, cpu->max)
              : std::string("- | - | -"))
      << " | " << (wall ? format("%.2f | %.2f", wall->median, wall->p90) : std::string("- | -"))
      << " | " << (cpu ? cpu->count : wall->count) << " |\n";
  return row.str();
}

}  // namespace

std::string mapBenchMarkdown(const MapBenchReport& r) {
  const SpeedResult& s = r.speed;
  std::ostringstream md;
  md << "# Dynamic map: " << r.scenario << " (" << r.duration_s << " s, " << s.scans
     << " scans, VLP-16 azimuth step " << r.azimuth_step_deg << " deg)\n\n"
     << "Resolution " << r.resolution_m << " m, ray range " << r.range_m
     << " m; CPU: CPU time of the one thread both run on (the cost on one core), wall: elapsed "
        "time; load average at the end "
     << r.load_average_1min << ".\n\n"
     << "## Local-map update per scan (truth poses)\n\n"
     << "| step | CPU median ms | CPU p90 ms | CPU max ms | wall median ms | wall p90 ms | scans "
        "|\n|---|---:|---:|---:|---:|---:|---:|\n"
     << timingRow("DynamicMap local update (rays + updates)", &s.local_ms, &s.local_wall_ms)
     << timingRow("same, on the baseline's scans", &s.local_ms_baseline_scans,
                  &s.local_wall_ms_baseline_scans)
     << timingRow("baseline OcTree::insertPointCloud", &s.baseline_ms, &s.baseline_wall_ms)
     << timingRow("prepare (deskew, crop, georeference)", nullptr, &s.prepare_ms)
     << timingRow("forgetting pass (1 per s)", nullptr, &s.forget_ms) << "\n"
     << "Speed-up on the same scans (median): CPU "
     << format("%.1fx", s.baseline_ms.median / std::max(1e-9, s.local_ms_baseline_scans.median))
     << ", wall "
     << format("%.1fx",
               s.baseline_wall_ms.median / std::max(1e-9, s.local_wall_ms_baseline_scans.median))
     << "; p90 CPU "
     << format("%.1fx", s.baseline_ms.p90 / std::max(1e-9, s.local_ms_baseline_scans.p90))
     << ". Flat with map size (CPU): median of the last 10 % of scans / first 10 %: DynamicMap "
     << format("%.2f / %.2f ms = %.2f", s.last_decile_median_ms, s.first_decile_median_ms,
               s.last_decile_median_ms / std::max(1e-9, s.first_decile_median_ms))
     << ", baseline "
     << format("%.1f / %.1f ms = %.2f", s.baseline_last_decile_ms, s.baseline_first_decile_ms,
               s.baseline_last_decile_ms / std::max(1e-9, s.baseline_first_decile_ms))
     << ".\n\nPoints per scan (after the crop) median " << s.points_per_scan.median
     << ", distinct free cells updated per scan median " << s.free_updates_per_scan.median
     << ". Local map memory: peak " << format("%.1f MB", s.peak_local_map_mb) << ", final "
     << format("%.1f MB", s.final_local_map_mb) << " (baseline tree after its scans "
     << format("%.1f MB", s.baseline_tree_mb) << "); local map to OctoMap binary bytes "
     << format("%.1f ms", s.local_export_ms) << " at the end.\n\n"
     << "## Quality against the simulator's static world (" << r.truth_cells << " truth cells at "
     << r.resolution_m << " m)\n\n"
     << "Ghost cells of moving cars and pedestrians in the local map 2 s after they left: "
     << format("%.2f %%", 100.0 * r.local_ghost_share) << " of " << r.local_ghost_checked
     << " cells.\n\n"
     << "Precision: occupied drive-map cells that are truth cells; recall: truth cells the map "
        "observed (rays reached them) that it has occupied (or, for a truth cell on a face, "
        "the cell across it). Exact: the same cell, a truth surface that lies on a cell face ("
     << r.truth_cells_on_faces - r.truth_cells
     << " more cells: the ground at z = 0, walls at whole metres) in both cells it bounds; "
        "floor-keyed: each truth point in the one cell floor() puts it in; 1 cell: within the "
        "3x3x3 neighbourhood of the floor-keyed truth.\n\n"
     << "| drive map from | precision | recall | precision (floor-keyed) | recall (floor-keyed) | "
        "precision (1 cell) | recall (1 cell) | occupied cells | truth cells observed | "
        "moving-object cells still occupied | scans inserted | not accepted | drive scans at the "
        "local pose | sensor position error median / p90 m |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const QualityRow& q : r.quality)
    md << "| " << q.solution << " | " << format("%.3f | %.3f", q.score.precision, q.score.recall)
       << " | " << format("%.3f | %.3f", q.score_floor_keyed.precision, q.score_floor_keyed.recall)
       << " | " << format("%.3f | %.3f", q.score_within_1.precision, q.score_within_1.recall)
       << " | " << q.score.map_occupied << " | " << q.score_floor_keyed.truth_observed << " | "
       << format("%.2f %%", 100.0 * q.drive_ghost_share) << " of " << q.drive_ghost_cells << " | "
       << q.scans_inserted << " | " << q.scans_not_accepted << " | "
       << q.drive_scans_at_fallback_pose << " | "
       << format("%.3f / %.3f", q.sensor_position_error_m.median, q.sensor_position_error_m.p90)
       << " |\n";
  return md.str();
}

bool writeMapBenchJson(const MapBenchReport& r, const std::string& path) {
  const SpeedResult& s = r.speed;
  std::ofstream out(path);
  out << "{\n  \"scenario\": \"" << r.scenario << "\", \"pipeline\": \"" << r.pipeline
      << "\", \"duration_s\": " << r.duration_s << ", \"resolution_m\": " << r.resolution_m
      << ", \"range_m\": " << r.range_m << ", \"azimuth_step_deg\": " << r.azimuth_step_deg
      << ", \"load_average_1min\": " << r.load_average_1min
      << ",\n  \"speed\": {\"scans\": " << s.scans << ", \"baseline_every\": " << s.baseline_every
      << ", \"local_ms\": " << quantilesJson(s.local_ms)
      << ", \"local_ms_on_baseline_scans\": " << quantilesJson(s.local_ms_baseline_scans)
      << ", \"baseline_insert_point_cloud_ms\": " << quantilesJson(s.baseline_ms)
      << ", \"local_wall_ms\": " << quantilesJson(s.local_wall_ms)
      << ", \"local_wall_ms_on_baseline_scans\": " << quantilesJson(s.local_wall_ms_baseline_scans)
      << ", \"baseline_insert_point_cloud_wall_ms\": " << quantilesJson(s.baseline_wall_ms)
      << ", \"prepare_ms\": " << quantilesJson(s.prepare_ms)
      << ", \"forget_ms\": " << quantilesJson(s.forget_ms)
      << ", \"first_decile_median_ms\": " << s.first_decile_median_ms
      << ", \"last_decile_median_ms\": " << s.last_decile_median_ms
      << ", \"baseline_first_decile_ms\": " << s.baseline_first_decile_ms
      << ", \"baseline_last_decile_ms\": " << s.baseline_last_decile_ms
      << ", \"points_per_scan\": " << quantilesJson(s.points_per_scan)
      << ", \"free_updates_per_scan\": " << quantilesJson(s.free_updates_per_scan)
      << ", \"peak_local_map_mb\": " << s.peak_local_map_mb
      << ", \"final_local_map_mb\": " << s.final_local_map_mb
      << ", \"baseline_tree_mb\": " << s.baseline_tree_mb
      << ", \"local_export_ms\": " << s.local_export_ms
      << "},\n  \"local_ghost_share\": " << r.local_ghost_share
      << ", \"local_ghost_checked\": " << r.local_ghost_checked
      << ", \"truth_cells\": " << r.truth_cells
      << ", \"truth_cells_on_faces\": " << r.truth_cells_on_faces << ",\n  \"quality\": [";
  for (size_t i = 0; i < r.quality.size(); ++i) {
    const QualityRow& q = r.quality[i];
    out << (i ? ",\n    " : "\n    ") << "{\"solution\": \"" << q.solution
        << "\", \"precision\": " << q.score.precision << ", \"recall\": " << q.score.recall
        << ", \"precision_floor_keyed\": " << q.score_floor_keyed.precision
        << ", \"recall_floor_keyed\": " << q.score_floor_keyed.recall
        << ", \"truth_observed_on_faces\": " << q.score.truth_observed
        << ", \"precision_within_1_cell\": " << q.score_within_1.precision
        << ", \"recall_within_1_cell\": " << q.score_within_1.recall
        << ", \"occupied_cells\": " << q.score.map_occupied
        << ", \"truth_observed\": " << q.score_floor_keyed.truth_observed
        << ", \"drive_ghost_share\": " << q.drive_ghost_share
        << ", \"drive_ghost_cells\": " << q.drive_ghost_cells
        << ", \"scans_inserted\": " << q.scans_inserted
        << ", \"scans_not_accepted\": " << q.scans_not_accepted
        << ", \"drive_scans_at_fallback_pose\": " << q.drive_scans_at_fallback_pose
        << ", \"sensor_position_error_m\": " << quantilesJson(q.sensor_position_error_m) << "}";
  }
  out << "\n  ]\n}\n";
  return bool(out);
}

}  // namespace ins_ndt_fdie
