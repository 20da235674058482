/** @brief String names of the core enums. */
#include <ins_ndt_fdie/types.h>

namespace ins_ndt_fdie {

const char* toString(GnssFixStatus status) {
  switch (status) {
    case GnssFixStatus::kNoFix:
      return "no_fix";
    case GnssFixStatus::kSingle:
      return "single";
    case GnssFixStatus::kSbas:
      return "sbas";
    case GnssFixStatus::kDgnss:
      return "dgnss";
    case GnssFixStatus::kRtkFloat:
      return "rtk_float";
    case GnssFixStatus::kRtkFixed:
      return "rtk_fixed";
  }
  return "unknown";
}

}  // namespace ins_ndt_fdie
