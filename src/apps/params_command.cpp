/** @brief `ins_ndt_fdie params`: prints a plugin's default parameters as YAML. */
#include "command_line.h"

#include <ins_ndt_fdie/plugin_loader.h>

#include <iostream>

namespace ins_ndt_fdie::apps {

namespace {
const char* kParamsUsage =
    "usage: ins_ndt_fdie params --class CLASS_NAME [--module libNAME.so]\n"
    "  prints the plugin's default parameters (the content of launch_cfg/params/*.yaml)\n";
}  // namespace

int paramsCommand(const std::vector<std::string>& args) {
  CommandLine cl("params", kParamsUsage);
  cl.option("class", true).option("module", false);
  return runSubcommand("params", kParamsUsage, args, [&]() {
    cl.parse(args);
    const PluginBase::Ptr plugin = createPlugin(cl.get("class"), cl.getOr("module", ""));
    plugin->defaultParams().printAsYAML(std::cout);
    return 0;
  });
}

}  // namespace ins_ndt_fdie::apps
