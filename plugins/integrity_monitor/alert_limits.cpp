/** @brief The alert-limit sets of Reid et al. 2019 by road type. */
#include "integrity_monitor_params.h"

#include <stdexcept>

namespace ins_ndt_fdie::integrity {

const std::vector<std::string>& alertLimitSetNames() {
  static const std::vector<std::string> names = {"local_street", "freeway"};
  return names;
}

AlertLimits alertLimitsByName(const std::string& name) {
  if (name == "local_street") return {0.29, 0.29, 1.30, 0.5};
  if (name == "freeway") return {0.57, 1.40, 1.30, 1.5};
  throw std::invalid_argument("unknown alert-limit set '" + name + "' (local_street, freeway)");
}

}  // namespace ins_ndt_fdie::integrity
