/** @brief `bench fdie`: the runs of a sweep aggregated over seeds, as Markdown and JSON. */
#pragma once

#include "fdie_bench_stats.h"

#include <string>
#include <vector>

namespace ins_ndt_fdie::bench {

struct FdieBenchReport {
  std::vector<RunStats> runs;  ///< every (pipeline, scenario, seed), in run order
};

/** One section per pipeline: Tables 4-6 (mean over seeds), per segment type, per seed, the
 *  FDE, the FDI and the NEES of the NDT covariances. */
std::string fdieBenchMarkdown(const FdieBenchReport& report);
/** Every run's statistics and the per-pipeline aggregates. */
std::string fdieBenchJson(const FdieBenchReport& report);
/** Writes whichever of the two paths is not empty; throws naming the file on failure. */
void writeReport(const FdieBenchReport& report, const std::string& md_path,
                 const std::string& json_path);

}  // namespace ins_ndt_fdie::bench
