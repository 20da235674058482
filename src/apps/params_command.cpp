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
  try {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
      std::cout << kParamsUsage;
      return 0;
    }
    cl.parse(args);
    const PluginBase::Ptr plugin = createPlugin(cl.get("class"), cl.getOr("module", ""));
    plugin->defaultParams().printAsYAML(std::cout);
    return 0;
  } catch (const UsageError& e) {
    std::cerr << e.what() << "\n" << kParamsUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ins_ndt_fdie params: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace ins_ndt_fdie::apps
