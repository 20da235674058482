/** @brief Results of `bench ndt` and their Markdown / JSON forms (no PCL here). */
#pragma once

#include "ndt_bench.h"

#include <scan_analysis.h>

#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

struct MethodStats {
  std::string name;  ///< ins_ndt_fdie | ins_ndt_fdie_idm | pcl_ndt
  int threads = 1;
  double translation_error_m = NAN;  ///< NaN without a reference
  double rotation_error_deg = NAN;
  double median_ms = 0.0;
  double median_cpu_ms = 0.0;  ///< process CPU time (all threads)
  int iterations = 0;
  bool converged = false;
  std::string reason;
};

struct BasinStart {
  std::string group;  ///< "0.5 m", "10 deg", ...
  Eigen::Isometry3d pose;
};

/** Success counts per start group, in the order the groups first appear. */
struct BasinStats {
  struct Group {
    std::string name;
    int successes = 0, total = 0;
    int false_accepts = 0;  ///< flagged converged, but outside the success tolerance
  };
  std::string name;
  std::vector<Group> groups;
  void add(const std::string& group, bool success, bool converged);
};

/** A whole matcher step (filter, selection rule, registration, window update). */
struct StepStats {
  double source_voxel_m = 0.0;
  size_t points = 0;
  bool used_idm = false;
  std::string reason;
  double median_ms = 0.0, median_cpu_ms = 0.0;
  double filter_ms = 0.0, analysis_ms = 0.0, align_ms = 0.0, window_update_ms = 0.0;
};

struct BenchReport {
  NdtBenchOptions options;
  size_t target_points = 0, source_points = 0;
  double voxel_filter_ms = 0.0, map_build_ms = 0.0, window_build_ms = 0.0, pcl_target_ms = 0.0;
  double analysis_ms = 0.0;
  /** 1-minute load average before and after the timing runs: others' jobs skew wall times
   *  (2-thread ones most) on a shared machine. Negative: unknown. */
  double load_before = -1.0, load_after = -1.0;
  ScanAnalysis analysis;
  std::vector<MethodStats> methods;
  std::vector<BasinStats> basins;
  std::vector<StepStats> steps;
};

std::string format(const char* fmt, double value);
std::string markdownReport(const BenchReport& report);
/** {"methods": {"ins_ndt_fdie": {...}, "ins_ndt_fdie_idm": {...}, "pcl_ndt": {...}}, ...} */
bool writeJsonReport(const BenchReport& report, const std::string& path);

}  // namespace ins_ndt_fdie
