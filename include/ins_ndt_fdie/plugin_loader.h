/** @brief Loads plugin modules (.so) with mrpt::system::loadPluginModule and creates classes by
 * name. */
#pragma once

#include <ins_ndt_fdie/plugin_base.h>

#include <string>
#include <vector>

namespace ins_ndt_fdie {

class PluginLoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/**
 * Folders searched for a module given by file name: $INS_NDT_FDIE_PLUGIN_PATH (':'-separated),
 * then the folder holding this library (libins_ndt_fdie_core.so: the modules are installed
 * beside it, so an installed or moved prefix finds its own modules), then the folders of the
 * build and of the configured install prefix, then the current folder.
 */
std::vector<std::string> pluginSearchPath();

/** Loads `module` (a file name or path) once; throws PluginLoadError listing where it looked. */
void loadModule(const std::string& module);

/**
 * Creates `class_name` (e.g. "ins_ndt_fdie::GnssOnly") after loading `module` if not empty;
 * throws PluginLoadError naming class and module if it is unknown or not a PluginBase.
 */
PluginBase::Ptr createPlugin(const std::string& class_name, const std::string& module);

}  // namespace ins_ndt_fdie
