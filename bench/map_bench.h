/** @brief `ins_ndt_fdie bench map`: results of the dynamic-map benchmark and their report. */
#pragma once

#include "map_quality.h"

#include <string>
#include <vector>

namespace ins_ndt_fdie {

struct Quantiles {
  double median = 0.0, p90 = 0.0, max = 0.0;
  size_t count = 0;
};
Quantiles quantilesOf(std::vector<double> values);

/** Local-map speed on the truth poses, against OcTree::insertPointCloud of the same scans. */
struct SpeedResult {
  // CPU time of the thread (what the update costs on one core) and wall time (what it took on
  // this machine, with the other jobs' share)
  Quantiles local_ms;                 ///< every scan: DynamicMap's local-map update, CPU
  Quantiles local_ms_baseline_scans;  ///< the same, on the scans the baseline also inserted
  Quantiles baseline_ms;              ///< OcTree::insertPointCloud, every baseline_every-th scan
  Quantiles local_wall_ms, local_wall_ms_baseline_scans, baseline_wall_ms;  ///< the same, wall
  Quantiles prepare_ms;  ///< deskew, crop, georeferencing
  Quantiles forget_ms;   ///< the forgetting passes (once per forget interval)
  double first_decile_median_ms = 0.0, last_decile_median_ms = 0.0;
  double baseline_first_decile_ms = 0.0, baseline_last_decile_ms = 0.0;
  Quantiles points_per_scan, free_updates_per_scan;
  double peak_local_map_mb = 0.0, final_local_map_mb = 0.0, baseline_tree_mb = 0.0;
  double local_export_ms = 0.0;  ///< local map -> OcTree -> binary bytes, at the end
  size_t scans = 0, baseline_every = 0;
};

struct QualityRow {
  std::string solution;              ///< truth or a pipeline solution
  OccupancyScore score;              ///< the same cell; a surface on a face is in both cells
  OccupancyScore score_floor_keyed;  ///< the same cell, a truth point in its floor() cell only
  OccupancyScore score_within_1;     ///< within one cell (of the floor()-keyed truth)
  double drive_ghost_share = 0.0;    ///< moving-object cells occupied in the final drive map
  size_t drive_ghost_cells = 0;
  size_t scans_inserted = 0, scans_not_accepted = 0;
  size_t drive_scans_at_fallback_pose = 0;  ///< no drive-solution pose: the local map's
  Quantiles sensor_position_error_m;        ///< of the drive map's scan poses against the truth
};

struct MapBenchReport {
  std::string scenario, pipeline;
  double duration_s = 0.0, resolution_m = 0.0, range_m = 0.0, azimuth_step_deg = 0.0;
  double load_average_1min = 0.0;
  SpeedResult speed;
  double local_ghost_share = 0.0;  ///< moving-object cells still occupied 2 s after
  size_t local_ghost_checked = 0;
  size_t truth_cells = 0;           ///< each surface point in its floor() cell
  size_t truth_cells_on_faces = 0;  ///< with a point on a cell face in both cells
  std::vector<QualityRow> quality;  ///< truth first
};

std::string mapBenchMarkdown(const MapBenchReport& r);
bool writeMapBenchJson(const MapBenchReport& r, const std::string& path);

}  // namespace ins_ndt_fdie
