/** @brief `bench fdie --out`: per scan of a matcher, its error and covariances beside the
 * INS/GNSS solution's at the same time (truth_scans_<matcher>.csv), to calibrate the FDE. */
#pragma once

#include "fdie_bench_stats.h"

#include <map>
#include <string>
#include <vector>

namespace ins_ndt_fdie::bench {

/**
 * Writes one row per scan: time, segment, window id, health (converged, IDM, NVTL, degenerate
 * directions, clusters, along-track share), the NDT position error (estimate - truth, ENU; NaN
 * where the evaluation had no epoch), ScanMatch::covariance's and registration_covariance's
 * position blocks (xx xy xz yy yz zz, m^2), the registration attitude variances (rad^2), the
 * truth heading (rad, ENU yaw), the INS/GNSS position error and covariance at the scan's time
 * (the epoch within 20 ms) and the FDE's choice and reason (empty without a decision).
 */
void writeTruthScansCsv(const std::string& path, const std::vector<TruthScan>& scans,
                        const std::map<double, Eigen::Vector3d>& ndt_errors,
                        const std::vector<NavSolution>& ins_states,
                        const std::map<double, Eigen::Vector3d>& ins_errors,
                        const std::vector<FdieDecision>& decisions);

}  // namespace ins_ndt_fdie::bench
