/**
 * @brief Which plugins of a pipeline file a nodelet of the split deployment hosts: its kind's
 * (by class name) or the ones its ~plugins names, each checked to be in the file and of the
 * kind. ROS-free, unit tested.
 */
#pragma once

#include <ins_ndt_fdie/pipeline.h>

#include <string>
#include <vector>

namespace ins_ndt_fdie::ros_host {

/** The plugin classes one nodelet kind hosts. */
struct PluginKind {
  std::string name;                      ///< e.g. "INS/GNSS filter"
  std::vector<std::string> class_names;  ///< e.g. ins_ndt_fdie::InsGnssFilter
};

/**
 * Instance names the nodelet hosts, in file order: `requested` (empty: every plugin of the
 * kind in the file). Throws ConfigError naming the file, the plugin and its class when a
 * requested name is not in the file or is not of the kind.
 */
std::vector<std::string> hostedPlugins(const PipelineConfig& config, const PluginKind& kind,
                                       const std::vector<std::string>& requested);

/** "a b,c" -> {a, b, c} (a ~plugins given as one launch argument). */
std::vector<std::string> splitNames(const std::string& text);

}  // namespace ins_ndt_fdie::ros_host
