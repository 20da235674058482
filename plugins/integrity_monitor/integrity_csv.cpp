/** @brief Writer of the integrity CSV. */
#include "integrity_csv.h"

#include <cstdio>
#include <stdexcept>

namespace ins_ndt_fdie::integrity {

const char* IntegrityCsv::header() {
  return "time_s,lateral_pl_m,longitudinal_pl_m,horizontal_pl_m,vertical_pl_m,heading_pl_deg,"
         "available,alert,fault_detected,lateral_al_m,longitudinal_al_m,vertical_al_m,"
         "heading_al_deg,lateral_inflation,longitudinal_inflation,vertical_inflation,reason,events";
}

IntegrityCsv::IntegrityCsv(const std::string& path) : file_(path), path_(path) {
  if (!file_) throw std::runtime_error(path + ": cannot write the integrity file");
  file_ << header() << "\n";
}

void IntegrityCsv::write(const IntegrityStatus& s, const std::array<double, 3>& inflation) {
  char line[400];
  std::snprintf(line, sizeof(line),
                "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,", s.t,
                s.lateral_protection_level_m, s.longitudinal_protection_level_m,
                s.horizontal_protection_level_m, s.vertical_protection_level_m,
                s.heading_protection_level_deg, s.available ? 1 : 0, s.alert() ? 1 : 0,
                s.fault_detected ? 1 : 0, s.lateral_alert_limit_m, s.longitudinal_alert_limit_m,
                s.vertical_alert_limit_m, s.heading_alert_limit_deg, inflation[0], inflation[1],
                inflation[2]);
  file_ << line << s.reason << "," << s.events << "\n";
  if (!file_) throw std::runtime_error(path_ + ": write failed");
}

}  // namespace ins_ndt_fdie::integrity
