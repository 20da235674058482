/** @brief `bench ndt_sim` results: per-scan cost by stage, errors vs truth, drift, IDM share. */
#pragma once

#include <ins_ndt_fdie/odometry_drift.h>
#include <ins_ndt_fdie/types.h>

#include <map>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/** One registered scan with the truth at its time and the segment it was taken in. */
struct SimScanRecord {
  ScanMatch match;
  Eigen::Isometry3d truth_body_in_world = Eigen::Isometry3d::Identity();  ///< scenario ENU
  std::string segment;                                                    ///< segments.csv label
};

/** Median / 90th percentile of one per-scan quantity. */
struct Spread {
  double median = 0.0, p90 = 0.0, max = 0.0;
  size_t count = 0;
};
Spread spreadOf(std::vector<double> values);

/** Per segment type: how the selection rule chose and how registration went. */
struct SegmentStats {
  size_t scans = 0, idm = 0, converged = 0;
  Spread relative_translation_cm;  ///< scan-to-scan motion error vs truth
  Spread absolute_2d_m;            ///< when the solution has absolute errors
};

/** Everything measured for one pipeline run. */
struct SimPipelineStats {
  std::string pipeline, solution, prior_solution;
  size_t scans = 0, matched = 0, converged = 0, idm = 0;
  std::map<std::string, size_t> reasons;
  double run_wall_s = 0.0, drive_s = 0.0, drive_m = 0.0;
  int threads = 1;
  /** Per matched scan [ms]: deskew, roi, voxel, selection, match, window_update, total. */
  std::map<std::string, Spread> cost_ms;
  Spread total_pure_ms, total_idm_ms, points_in, points_used, iterations;
  Spread relative_translation_cm, relative_rotation_deg;  ///< consecutive scans vs truth
  bool has_absolute = false;  ///< the solution lives in a geodetic datum
  Spread absolute_2d_m, absolute_3d_m, prior_2d_m, prior_3d_m;
  double absolute_2d_rmse_m = 0.0, prior_2d_rmse_m = 0.0;
  OdometryDrift drift;
  std::map<std::string, SegmentStats> segments;
};

/** Per-scan metrics (all but the absolute ones, which need the datum) from the records. */
SimPipelineStats scanStatistics(const std::vector<SimScanRecord>& records);

struct SimBenchReport {
  std::string scenario;
  double azimuth_step_deg = 0.0, duration_s = 0.0;
  double mean_points_per_scan = 0.0;
  double load_average_1min = 0.0;
  std::vector<SimPipelineStats> runs;
};

std::string simBenchMarkdown(const SimBenchReport& report);
bool writeSimBenchJson(const SimBenchReport& report, const std::string& path);

}  // namespace ins_ndt_fdie
