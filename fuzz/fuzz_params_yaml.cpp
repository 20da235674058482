/**
 * @brief Fuzzes each plugin's parameter loading through the plugin's own initialize(), as a
 * pipeline loads it: the first byte picks the plugin, the rest is its params map. Errors must
 * be ConfigErrors (std::runtime_errors naming the key).
 */
#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/plugin_loader.h>

#include "fuzz_target.h"
#include "fuzz_yaml_text.h"

INS_NDT_FDIE_FUZZ_TARGET(params_yaml) {
  static const std::pair<const char*, const char*> kPlugins[] = {
      {"ins_ndt_fdie::GnssOnly", "libins_ndt_fdie_gnss_only.so"},
      {"ins_ndt_fdie::InsGnssFilter", "libins_ndt_fdie_ins_gnss_filter.so"},
      {"ins_ndt_fdie::NdtMatcher", "libins_ndt_fdie_ndt_matcher.so"},
      {"ins_ndt_fdie::FdieArbitrator", "libins_ndt_fdie_fdie_arbitrator.so"}};
  if (size < 1) return 0;
  const auto& [class_name, module] = kPlugins[data[0] % 4];
  const auto y = ins_ndt_fdie::fuzz::parseYaml(data + 1, size - 1);
  if (!y) return 0;
  const auto plugin = ins_ndt_fdie::createPlugin(class_name, module);
  try {
    plugin->initialize(*y, ins_ndt_fdie::PipelineContext{});
  } catch (const std::runtime_error&) {
  }
  return 0;
}
