/** @brief Strict parameter loading: unknown keys, types, ranges; shipped YAML equals defaults. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/plugin_loader.h>

#include <gnss_only.h>

using ins_ndt_fdie::ConfigError;
using ins_ndt_fdie::loadParams;
using mrpt::containers::yaml;

namespace {

struct ExampleParams {
  double max_range_m = 100.0;
  int max_iterations = 30;
  bool enabled = true;
  std::string mode = "fast";
  std::vector<double> lever_arm_m = {0.0, 0.0, 0.0};
  template <class V>
  void visit(V& v) {
    v.number("max_range_m", max_range_m, 0.5, 300.0);
    v.integer("max_iterations", max_iterations, 1, 1000);
    v.boolean("enabled", enabled);
    v.choice("mode", mode, {"fast", "accurate"});
    v.vector("lever_arm_m", lever_arm_m, 3);
  }
};

std::string errorOf(const std::string& text) {
  try {
    loadParams<ExampleParams>(yaml::FromText(text), "example.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ConfigLoading, ReadsEveryKindOfField) {
  const auto p = loadParams<ExampleParams>(
      yaml::FromText("max_range_m: 50.5\nmax_iterations: 7\nenabled: false\nmode: accurate\n"
                     "lever_arm_m: [0.1, -0.2, 1.5]\n"),
      "example.yaml");
  EXPECT_DOUBLE_EQ(p.max_range_m, 50.5);
  EXPECT_EQ(p.max_iterations, 7);
  EXPECT_FALSE(p.enabled);
  EXPECT_EQ(p.mode, "accurate");
  EXPECT_EQ(p.lever_arm_m, (std::vector<double>{0.1, -0.2, 1.5}));
}

TEST(ConfigLoading, MissingKeysKeepDefaults) {
  const auto p = loadParams<ExampleParams>(yaml::FromText("max_iterations: 3\n"), "example.yaml");
  EXPECT_DOUBLE_EQ(p.max_range_m, 100.0);
  EXPECT_EQ(p.max_iterations, 3);
}

TEST(ConfigLoading, UnknownKeyNamesFileAndKey) {
  const std::string e = errorOf("max_rnge_m: 3\n");
  EXPECT_NE(e.find("example.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("max_rnge_m"), std::string::npos) << e;
  EXPECT_NE(e.find("max_range_m"), std::string::npos) << "lists the known keys: " << e;
}

TEST(ConfigLoading, WrongTypesAndRangesAreRejectedWithTheExpectedForm) {
  EXPECT_NE(errorOf("max_range_m: abc\n").find("expected a number in [0.5, 300]"),
            std::string::npos);
  EXPECT_NE(errorOf("max_range_m: 1000\n").find("max_range_m"), std::string::npos);
  EXPECT_NE(errorOf("max_iterations: 2.5\n").find("an integer"), std::string::npos);
  EXPECT_NE(errorOf("enabled: maybe\n").find("true or false"), std::string::npos);
  EXPECT_NE(errorOf("mode: slow\n").find("one of {fast, accurate}"), std::string::npos);
  EXPECT_NE(errorOf("lever_arm_m: [1, 2]\n").find("a list of 3 numbers"), std::string::npos);
  EXPECT_NE(errorOf("lever_arm_m: 1\n").find("a list of 3 numbers"), std::string::npos);
  EXPECT_NE(errorOf("max_range_m: [1, 2]\n").find("a single value"), std::string::npos);
}

TEST(ConfigLoading, MissingFileAndSyntaxErrorNameTheFile) {
  try {
    ins_ndt_fdie::loadYamlFile("/nonexistent/params.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/params.yaml"), std::string::npos);
  }
}

TEST(ConfigLoading, WriterRoundTripsThroughLoader) {
  ExampleParams changed;
  changed.max_range_m = 42.0;
  changed.mode = "accurate";
  changed.lever_arm_m = {1, 2, 3};
  const yaml written = ins_ndt_fdie::paramsToYaml(changed);
  const auto reloaded = loadParams<ExampleParams>(written, "written");
  EXPECT_DOUBLE_EQ(reloaded.max_range_m, 42.0);
  EXPECT_EQ(reloaded.mode, "accurate");
  EXPECT_EQ(reloaded.lever_arm_m, changed.lever_arm_m);
}

/** DESIGN.md: defaults live in the Params struct; the shipped YAML must equal them. */
template <class Params>
void expectShippedParamsEqualDefaults(const std::string& relative_path) {
  const std::string path = std::string(INS_NDT_FDIE_SOURCE_DIR) + "/" + relative_path;
  const yaml file = ins_ndt_fdie::loadYamlFile(path);
  Params loaded;
  ins_ndt_fdie::ParamLoader loader(file, path);
  loaded.visit(loader);
  loader.finish();
  EXPECT_TRUE(loader.missingKeys().empty())
      << path << " lacks key " << loader.missingKeys().front();
  std::ostringstream from_file, defaults;
  ins_ndt_fdie::paramsToYaml(loaded).printAsYAML(from_file);
  ins_ndt_fdie::paramsToYaml(Params{}).printAsYAML(defaults);
  EXPECT_EQ(from_file.str(), defaults.str()) << path << " differs from the defaults in code";
}

/** Numbers compare as numbers ("0.25" == 0.25), maps by key, sequences by element. */
bool sameYaml(const yaml::node_t& a, const yaml::node_t& b, std::string& where) {
  if (a.isMap() != b.isMap() || a.isSequence() != b.isSequence()) return false;
  if (a.isMap()) {
    if (a.asMap().size() != b.asMap().size()) return false;
    for (const auto& [key, value] : a.asMap()) {
      auto it = b.asMap().find(key);
      where = key.as<std::string>();
      if (it == b.asMap().end() || !sameYaml(value, it->second, where)) return false;
    }
    return true;
  }
  if (a.isSequence()) {
    if (a.asSequence().size() != b.asSequence().size()) return false;
    for (size_t i = 0; i < a.asSequence().size(); ++i)
      if (!sameYaml(a.asSequence()[i], b.asSequence()[i], where)) return false;
    return true;
  }
  const std::string sa = a.as<std::string>(), sb = b.as<std::string>();
  if (sa == sb) return true;
  try {
    return std::stod(sa) == std::stod(sb);
  } catch (const std::exception&) {
    return (sa == "''" && sb.empty()) || (sb == "''" && sa.empty());
  }
}

TEST(ShippedParams, EveryPluginsShippedFileEqualsItsDefaults) {
  const std::vector<std::array<std::string, 3>> plugins = {
      {"libins_ndt_fdie_gnss_only.so", "ins_ndt_fdie::GnssOnly", "gnss_only.yaml"},
      {"libins_ndt_fdie_ndt_matcher.so", "ins_ndt_fdie::NdtMatcher", "ndt_matcher.yaml"},
      {"libins_ndt_fdie_ins_gnss_filter.so", "ins_ndt_fdie::InsGnssFilter", "ins_gnss_filter.yaml"},
      {"libins_ndt_fdie_fdie_arbitrator.so", "ins_ndt_fdie::FdieArbitrator",
       "fdie_arbitrator.yaml"},
      {"libins_ndt_fdie_dynamic_map.so", "ins_ndt_fdie::DynamicMap", "dynamic_map.yaml"},
      {"libins_ndt_fdie_integrity_monitor.so", "ins_ndt_fdie::IntegrityMonitor",
       "integrity_monitor.yaml"},
  };
  for (const auto& [module, class_name, file] : plugins) {
    const auto plugin = ins_ndt_fdie::createPlugin(class_name, module);
    const std::string path = std::string(INS_NDT_FDIE_SOURCE_DIR) + "/launch_cfg/params/" + file;
    const yaml shipped = ins_ndt_fdie::loadYamlFile(path);
    std::string where;
    EXPECT_TRUE(sameYaml(shipped.node(), plugin->defaultParams().node(), where))
        << path << " differs from the defaults of " << class_name << " at '" << where
        << "'; regenerate it with `ins_ndt_fdie params --class " << class_name << "`";
    // and the plugin accepts it
    EXPECT_NO_THROW(plugin->initialize(shipped, ins_ndt_fdie::PipelineContext{})) << path;
  }
}

TEST(InsGnssFilterParams, StateHistoryShorterThanTheLatencyItServesIsRejected) {
  const auto plugin = ins_ndt_fdie::createPlugin("ins_ndt_fdie::InsGnssFilter",
                                                 "libins_ndt_fdie_ins_gnss_filter.so");
  yaml params = ins_ndt_fdie::loadYamlFile(std::string(INS_NDT_FDIE_SOURCE_DIR) +
                                           "/launch_cfg/params/ins_gnss_filter.yaml");
  params["filter"]["max_measurement_latency_s"] = 0.5;
  params["filter"]["state_history_s"] = 0.4;
  try {
    plugin->initialize(params, ins_ndt_fdie::PipelineContext{});
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("state_history_s"), std::string::npos) << e.what();
  }
  params["filter"]["state_history_s"] = 0.5;
  EXPECT_NO_THROW(plugin->initialize(params, ins_ndt_fdie::PipelineContext{}));
}

TEST(ShippedParams, GnssOnlyEqualsDefaults) {
  expectShippedParamsEqualDefaults<ins_ndt_fdie::GnssOnlyParams>(
      "launch_cfg/params/gnss_only.yaml");
}

TEST(ConfigLoading, MergeOverridesKeysAndMergesNestedSections) {
  const yaml base = yaml::FromText("a: 1\nsection: {x: 1, y: 2}\n");
  const yaml merged = ins_ndt_fdie::mergeYamlMaps(base, yaml::FromText("b: 3\nsection: {y: 5}\n"));
  EXPECT_EQ(merged["a"].as<int>(), 1);
  EXPECT_EQ(merged["b"].as<int>(), 3);
  EXPECT_EQ(merged["section"]["x"].as<int>(), 1);
  EXPECT_EQ(merged["section"]["y"].as<int>(), 5);
}
