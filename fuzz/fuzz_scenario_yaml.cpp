/** @brief Fuzzes the simulator's scenario loader (sim::parseScenario). Errors: ConfigErrors. */
#include <ins_ndt_fdie/config.h>

#include "scenario.h"
#include "fuzz_target.h"
#include "fuzz_yaml_text.h"

INS_NDT_FDIE_FUZZ_TARGET(scenario_yaml) {
  const auto y = ins_ndt_fdie::fuzz::parseYaml(data, size);
  if (!y) return 0;
  try {
    ins_ndt_fdie::sim::parseScenario(*y, "fuzz_input.yaml");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
