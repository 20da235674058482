/** @brief DIR/integrity_<solution>.csv: one row per output epoch of the solution. */
#pragma once

#include <ins_ndt_fdie/types.h>

#include <array>
#include <fstream>
#include <string>

namespace ins_ndt_fdie::integrity {

/** Columns: time_s, lateral_pl_m, longitudinal_pl_m, horizontal_pl_m, vertical_pl_m,
 *  heading_pl_deg, available, alert, fault_detected, lateral_al_m, longitudinal_al_m,
 *  vertical_al_m, heading_al_deg, lateral_inflation, longitudinal_inflation,
 *  vertical_inflation (the consistency factors the levels used), reason, events (0/1 flags;
 *  events ';'-separated). */
class IntegrityCsv {
 public:
  /** Throws std::runtime_error when the file cannot be written. */
  explicit IntegrityCsv(const std::string& path);
  /** inflation: the lateral, longitudinal and vertical factors of the epoch (>= 1). */
  void write(const IntegrityStatus& status, const std::array<double, 3>& inflation = {1, 1, 1});
  void flush() { file_.flush(); }
  static const char* header();

 private:
  std::ofstream file_;
  std::string path_;
};

}  // namespace ins_ndt_fdie::integrity
