/** @brief The NdtMatcher's per-scan CSV (ndt_scans_<solution>.csv): one row per ScanMatch. */
#pragma once

#include <ins_ndt_fdie/types.h>

#include <fstream>
#include <string>

namespace ins_ndt_fdie {

/**
 * Writes the header on construction and one row per scan: timing [ms], pose and prior [m],
 * their quaternions, standard deviations [m, deg], registration figures, and the free-text
 * detail last (quoted). Rows have no length limit.
 */
class NdtScanCsvWriter {
 public:
  /** Throws std::runtime_error naming the path when it cannot be written. */
  explicit NdtScanCsvWriter(const std::string& path);
  void write(const ScanMatch& m);

  /** The header line (without the newline). */
  static const char* header();

 private:
  std::ofstream out_;
};

}  // namespace ins_ndt_fdie
