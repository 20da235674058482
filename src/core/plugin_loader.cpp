/** @brief Module loading (mrpt::system::loadPluginModule) and class creation by name. */
#include <ins_ndt_fdie/plugin_loader.h>

#include <mrpt/rtti/CObject.h>
#include <mrpt/system/os.h>

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <sstream>

namespace ins_ndt_fdie {
namespace fs = std::filesystem;

namespace {

/** The folder of the shared library this function is compiled into ("" if unknown). */
std::string folderOfThisLibrary() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&folderOfThisLibrary), &info) == 0 || !info.dli_fname)
    return "";
  return fs::path(info.dli_fname).parent_path().string();
}

}  // namespace

std::vector<std::string> pluginSearchPath() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("INS_NDT_FDIE_PLUGIN_PATH")) {
    std::stringstream s(env);
    std::string dir;
    while (std::getline(s, dir, ':'))
      if (!dir.empty()) dirs.push_back(dir);
  }
  if (const std::string own = folderOfThisLibrary(); !own.empty()) dirs.push_back(own);
  dirs.push_back(INS_NDT_FDIE_PLUGIN_DIR_AT_BUILD);
  dirs.push_back(INS_NDT_FDIE_PLUGIN_DIR_INSTALLED);
  dirs.push_back(".");
  return dirs;
}

namespace {

std::string resolveModule(const std::string& module) {
  if (module.find('/') != std::string::npos) {
    if (fs::exists(module)) return module;
    throw PluginLoadError("plugin module '" + module + "' does not exist");
  }
  std::string searched;
  for (const auto& dir : pluginSearchPath()) {
    const fs::path candidate = fs::path(dir) / module;
    if (fs::exists(candidate)) return candidate.string();
    searched += "\n  " + candidate.string();
  }
  throw PluginLoadError("plugin module '" + module + "' not found; looked in:" + searched +
                        "\n(set INS_NDT_FDIE_PLUGIN_PATH to add folders)");
}

}  // namespace

void loadModule(const std::string& module) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  const std::string path = resolveModule(module);
  if (loaded.count(path)) return;
  std::string errors;
  if (!mrpt::system::loadPluginModule(path, errors))
    throw PluginLoadError("plugin module '" + path + "' could not be loaded: " + errors);
  loaded.insert(path);
}

PluginBase::Ptr createPlugin(const std::string& class_name, const std::string& module) {
  if (!module.empty()) loadModule(module);
  const std::string where = module.empty() ? "" : " (module '" + module + "')";
  mrpt::rtti::registerAllPendingClasses();
  if (!mrpt::rtti::findRegisteredClass(class_name, /*allow_ignore_namespace=*/false))
    throw PluginLoadError("plugin class '" + class_name + "' is not registered" + where);
  mrpt::rtti::CObject::Ptr object = mrpt::rtti::classFactory(class_name);
  if (!object)
    throw PluginLoadError("class '" + class_name + "'" + where + " cannot be created (abstract?)");
  auto plugin = std::dynamic_pointer_cast<PluginBase>(object);
  if (!plugin)
    throw PluginLoadError("class '" + class_name + "'" + where +
                          " is not an ins_ndt_fdie::PluginBase");
  plugin->setName(class_name);
  return plugin;
}

}  // namespace ins_ndt_fdie
