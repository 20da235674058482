/** @brief fdie_decisions_<solution>.csv writer. */
#include "fdie_decision_log.h"

#include <cstdio>
#include <stdexcept>

namespace ins_ndt_fdie::fdie {
namespace {

const char* kHeader =
    "time_s,choice,reason,ndt_health,test_performed,test_statistic,test_threshold,test_dof,"
    "position_difference_m,ndt_horizontal_std_m,ins_horizontal_std_m,hpl_m,vpl_m,"
    "fdi_height_branch,fdi_roll_branch,fed_back,detail";

/** `text` as one CSV field: quoted, inner quotes doubled. */
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

DecisionLog::DecisionLog(const std::string& path) : out_(std::make_unique<std::ofstream>(path)) {
  if (!*out_) throw std::runtime_error("cannot write " + path);
  *out_ << kHeader << "\n";
}

void DecisionLog::write(const FdieDecision& d, const DecisionContext& c) {
  if (!out_) return;
  char numbers[512];
  std::snprintf(numbers, sizeof(numbers), "%.4f,%s,%s,%s,%d,%.5g,%.5g,%d,%.4g,%.4g,%.4g,%.4g,%.4g,",
                d.t, d.choice.c_str(), d.reason.c_str(), quoted(d.ndt_health).c_str(),
                d.test_performed, d.test_statistic, d.test_threshold, d.test_dof,
                c.position_difference_m, c.ndt_horizontal_std_m, c.ins_horizontal_std_m, c.hpl_m,
                c.vpl_m);
  *out_ << numbers << d.fdi_height_branch << "," << d.fdi_roll_branch << "," << d.fed_back << ","
        << quoted(d.detail) << "\n";
}

void DecisionLog::flush() {
  if (out_) out_->flush();
}

}  // namespace ins_ndt_fdie::fdie
