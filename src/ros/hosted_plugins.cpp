/** @brief hostedPlugins(): a split nodelet's plugins, checked against the pipeline file. */
#include "hosted_plugins.h"

#include <ins_ndt_fdie/config.h>

#include <algorithm>
#include <sstream>

namespace ins_ndt_fdie::ros_host {

std::vector<std::string> hostedPlugins(const PipelineConfig& config, const PluginKind& kind,
                                       const std::vector<std::string>& requested) {
  const auto of_kind = [&kind](const PluginSpec& spec) {
    return std::find(kind.class_names.begin(), kind.class_names.end(), spec.class_name) !=
           kind.class_names.end();
  };
  for (const std::string& name : requested) {
    const auto spec = std::find_if(config.plugins.begin(), config.plugins.end(),
                                   [&name](const PluginSpec& s) { return s.name == name; });
    if (spec == config.plugins.end()) {
      std::string names;
      for (const PluginSpec& s : config.plugins) names += (names.empty() ? "" : ", ") + s.name;
      throw ConfigError(config.path + ": the " + kind.name + " nodelet's plugin '" + name +
                        "' is not in the pipeline (its plugins: " + names + ")");
    }
    if (!of_kind(*spec)) {
      std::string classes;
      for (const std::string& c : kind.class_names) classes += (classes.empty() ? "" : ", ") + c;
      throw ConfigError(config.path + ": plugin '" + name + "' is a " + spec->class_name +
                        ", not of the " + kind.name + " nodelet's kind (" + classes + ")");
    }
  }
  std::vector<std::string> hosted;
  for (const PluginSpec& spec : config.plugins) {
    const bool named = std::find(requested.begin(), requested.end(), spec.name) != requested.end();
    if (requested.empty() ? of_kind(spec) : named) hosted.push_back(spec.name);
  }
  return hosted;
}

std::vector<std::string> splitNames(const std::string& text) {
  std::string spaced = text;
  std::replace(spaced.begin(), spaced.end(), ',', ' ');
  std::istringstream in(spaced);
  std::vector<std::string> names;
  for (std::string name; in >> name;) names.push_back(name);
  return names;
}

}  // namespace ins_ndt_fdie::ros_host
