/** @brief `bench fdie`: the Markdown table of the filters' own position covariance (NEES). */
#pragma once

#include "fdie_bench_stats.h"

#include <sstream>
#include <vector>

namespace ins_ndt_fdie::bench {

/** Position NEES of every solution with a covariance: spread over seeds, per segment type. */
void positionNeesTable(std::ostringstream& md, const std::vector<const RunStats*>& runs);

}  // namespace ins_ndt_fdie::bench
