/** @brief fdie_decisions_<solution>.csv: one row per FDE decision (FdieDecision and context). */
#pragma once

#include <ins_ndt_fdie/types.h>

#include <fstream>
#include <limits>
#include <memory>
#include <string>

namespace ins_ndt_fdie::fdie {

/** The numbers a decision row carries beside the FdieDecision itself. */
struct DecisionContext {
  double ndt_horizontal_std_m = std::numeric_limits<double>::quiet_NaN();
  double ins_horizontal_std_m = std::numeric_limits<double>::quiet_NaN();
  double position_difference_m = std::numeric_limits<double>::quiet_NaN();  ///< |NDT - INS|
  double hpl_m = std::numeric_limits<double>::quiet_NaN();
  double vpl_m = std::numeric_limits<double>::quiet_NaN();
};

/** Writes the CSV (header at open); a default-constructed log writes nothing. */
class DecisionLog {
 public:
  DecisionLog() = default;
  /** Throws std::runtime_error naming the file when it cannot be written. */
  explicit DecisionLog(const std::string& path);
  void write(const FdieDecision& d, const DecisionContext& c);
  void flush();
  bool isOpen() const { return out_ != nullptr; }

 private:
  std::unique_ptr<std::ofstream> out_;
};

}  // namespace ins_ndt_fdie::fdie
