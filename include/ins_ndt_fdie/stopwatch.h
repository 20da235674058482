/** @brief Wall time of a processing step, for the plugins' per-scan timing fields. */
#pragma once

#include <chrono>

namespace ins_ndt_fdie {

/** [ms] steady-clock time since `start`. */
inline double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace ins_ndt_fdie
