/** @brief Parsing and validation of pipeline files (the YAML files in launch_cfg/pipelines). */
#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/pipeline.h>

#include <algorithm>
#include <filesystem>

namespace ins_ndt_fdie {
namespace {

using mrpt::containers::yaml;
namespace fs = std::filesystem;

void requireKnownKeys(const yaml& node, const std::vector<std::string>& allowed,
                      const std::string& where) {
  if (!node.isMap()) throw ConfigError(where + ": expected a map");
  for (const auto& [key_node, value] : node.asMap()) {
    const std::string key = key_node.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string known;
      for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
      throw ConfigError(where + ": unknown key '" + key + "'; known keys: {" + known + "}");
    }
  }
}

std::string requiredText(const yaml& node, const std::string& key, const std::string& where) {
  if (!node.has(key) || !node[key].isScalar())
    throw ConfigError(where + ": key '" + key + "' is required (a string)");
  return node[key].as<std::string>();
}

std::string optionalText(const yaml& node, const std::string& key, const std::string& fallback) {
  return node.has(key) ? node[key].as<std::string>() : fallback;
}

TopicMap parseInputs(const yaml& node, const std::string& where) {
  TopicMap topics;
  requireKnownKeys(node, {"topics", "required", "reorder_window_s", "max_stamp_jump_s"}, where);
  if (node.has("topics")) {
    requireKnownKeys(node["topics"], TopicMap::knownRoles(), where + ".topics");
    for (const auto& [role, topic] : node["topics"].asMap())
      topics.topic_by_role[role.as<std::string>()] = topic.as<std::string>();
  }
  if (node.has("required")) {
    if (!node["required"].isSequence())
      throw ConfigError(where + ".required: expected a list of roles");
    for (const auto& role : node["required"].asSequence()) {
      const std::string r = role.as<std::string>();
      if (!topics.topic_by_role.count(r))
        throw ConfigError(where + ".required: role '" + r + "' has no entry in topics");
      topics.required_roles.push_back(r);
    }
  }
  ParamLoader loader(node, where);  // keys were checked above; only the number is read here
  loader.number("reorder_window_s", topics.reorder_window_s, 0.0, 60.0);
  loader.number("max_stamp_jump_s", topics.max_stamp_jump_s, 0.01, 3600.0);
  return topics;
}

PluginSpec parsePlugin(const yaml& node, const std::string& where, const fs::path& config_dir) {
  requireKnownKeys(node, {"module", "class_name", "name", "observes", "params"}, where);
  PluginSpec spec;
  spec.module = optionalText(node, "module", "");
  spec.class_name = requiredText(node, "class_name", where);
  spec.name = optionalText(node, "name", spec.class_name);
  if (node.has("observes")) {
    if (!node["observes"].isSequence())
      throw ConfigError(where + ".observes: expected a list of '" + kSensorsNode +
                        "' and plugin names");
    for (const auto& observed : node["observes"].asSequence())
      spec.observes.push_back(observed.as<std::string>());
  }
  if (!node.has("params")) return spec;
  yaml params(node["params"].node());  // a copy: the file key is removed below
  if (params.isNullNode()) return spec;
  if (!params.isMap()) throw ConfigError(where + ".params: expected a map");
  yaml base = yaml::Map();
  if (params.has("file")) {
    const fs::path file = config_dir / params["file"].as<std::string>();
    base = loadYamlFile(file.lexically_normal().string());
    params.asMap().erase(yaml::node_t(std::string("file")));
  }
  spec.params = mergeYamlMaps(base, params);
  return spec;
}

/**
 * Checks the graph of the plugins' `observes` lists (names exist, none twice, no plugin
 * observing itself: its own output would come back to it forever) and fills the default of
 * the plugins without one: the sensors and every plugin listed before.
 */
void connectGraph(std::vector<PluginSpec>& plugins, const std::vector<bool>& observes_given,
                  const std::string& path) {
  std::vector<std::string> names;
  for (size_t i = 0; i < plugins.size(); ++i) {
    const std::string where = path + ": plugins[" + std::to_string(i) + "]";
    if (plugins[i].name == kSensorsNode)
      throw ConfigError(where + ".name: '" + kSensorsNode + "' names the data source");
    if (std::find(names.begin(), names.end(), plugins[i].name) != names.end())
      throw ConfigError(where + ".name: '" + plugins[i].name +
                        "' is the name of an earlier plugin (names must be unique)");
    names.push_back(plugins[i].name);
  }
  for (size_t i = 0; i < plugins.size(); ++i) {
    PluginSpec& spec = plugins[i];
    const std::string where = path + ": plugins[" + std::to_string(i) + "].observes";
    if (!observes_given[i]) {
      spec.observes = {kSensorsNode};
      for (size_t j = 0; j < i; ++j) spec.observes.push_back(plugins[j].name);
      continue;
    }
    std::vector<std::string> seen;
    for (const std::string& observed : spec.observes) {
      if (observed == spec.name)
        throw ConfigError(where + ": plugin '" + spec.name +
                          "' cannot observe itself (its output would come back to it forever)");
      if (observed != kSensorsNode &&
          std::find(names.begin(), names.end(), observed) == names.end()) {
        std::string known = kSensorsNode;
        for (const auto& n : names) known += ", " + n;
        throw ConfigError(where + ": unknown node '" + observed + "'; known: {" + known + "}");
      }
      if (std::find(seen.begin(), seen.end(), observed) != seen.end())
        throw ConfigError(where + ": '" + observed + "' is listed twice");
      seen.push_back(observed);
    }
  }
}

}  // namespace

namespace {

/** The "Message:" line of an MRPT exception's text (the whole text when it has none). */
std::string mrptMessage(const std::string& what) {
  const size_t at = what.find("Message:");
  if (at == std::string::npos) return what;
  const size_t begin = what.find_first_not_of(' ', at + 8);
  return what.substr(begin, what.find('\n', begin) - begin);
}

}  // namespace

static PipelineConfig parsePipeline(const yaml& y, const std::string& path);

PipelineConfig PipelineConfig::fromFile(const std::string& path) {
  return fromYaml(loadYamlFile(path), path);
}

PipelineConfig PipelineConfig::fromYaml(const yaml& y, const std::string& path) {
  try {
    return parsePipeline(y, path);
  } catch (const std::logic_error& e) {
    // MRPT's yaml reports a value of the wrong shape (a map where a text is expected) as a
    // logic_error: a configuration error like any other.
    throw ConfigError(path + ": a value has the wrong form: " + mrptMessage(e.what()));
  }
}

static PipelineConfig parsePipeline(const yaml& y, const std::string& path) {
  PipelineConfig c;
  c.path = path;
  const fs::path config_dir = fs::path(path).parent_path();
  requireKnownKeys(y, {"name", "datum", "solutions", "inputs", "plugins"}, path);
  c.name = requiredText(y, "name", path);
  if (y.has("datum")) {
    requireKnownKeys(y["datum"], {"source", "file"}, path + ": datum");
    c.datum_source = optionalText(y["datum"], "source", "first_fix");
    if (c.datum_source != "first_fix" && c.datum_source != "file")
      throw ConfigError(path + ": datum.source: expected first_fix or file, got '" +
                        c.datum_source + "'");
    if (c.datum_source == "file") {
      c.datum_file = (config_dir / requiredText(y["datum"], "file", path + ": datum"))
                         .lexically_normal()
                         .string();
    }
  }
  if (y.has("solutions")) {
    requireKnownKeys(y["solutions"], {"primary", "baseline"}, path + ": solutions");
    c.primary_solution = optionalText(y["solutions"], "primary", "");
    c.baseline_solution = optionalText(y["solutions"], "baseline", "");
  }
  if (c.primary_solution.empty())
    throw ConfigError(path +
                      ": key 'solutions.primary' is required (the solution written as "
                      "trajectory.csv)");
  if (y.has("inputs")) c.topics = parseInputs(y["inputs"], path + ": inputs");
  if (!y.has("plugins") || !y["plugins"].isSequence() || y["plugins"].asSequence().empty())
    throw ConfigError(path + ": key 'plugins' is required (a non-empty list)");
  const auto& plugins = y["plugins"].asSequence();
  std::vector<bool> observes_given;
  for (size_t i = 0; i < plugins.size(); ++i) {
    const yaml node(plugins[i]);
    c.plugins.push_back(
        parsePlugin(node, path + ": plugins[" + std::to_string(i) + "]", config_dir));
    observes_given.push_back(node.isMap() && node.has("observes"));
  }
  connectGraph(c.plugins, observes_given, path);
  return c;
}

}  // namespace ins_ndt_fdie
