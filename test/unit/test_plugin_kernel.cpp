/** @brief Plugin kernel: loading modules and classes by name, errors, pipelines from YAML. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/pipeline.h>
#include <ins_ndt_fdie/plugin_loader.h>

#include "echo_plugin.h"
#include "test_paths.h"

using namespace ins_ndt_fdie;
using mrpt::containers::yaml;

namespace {

std::string loadErrorOf(const std::string& class_name, const std::string& module) {
  try {
    createPlugin(class_name, module);
  } catch (const PluginLoadError& e) {
    return e.what();
  }
  return "";
}

std::vector<SensorMessage> imuMessages(int count) {
  std::vector<SensorMessage> out;
  for (int i = 0; i < count; ++i) {
    ImuSample s;
    s.t = 100.0 + 0.01 * i;
    out.push_back({"/imu", s});
  }
  return out;
}

const char* kEchoChain = R"(
name: echo_chain
solutions: {primary: first}
plugins:
  - class_name: ins_ndt_fdie_test::Echo
    name: first
    params: {solution_name: first, offset_m: 10}
  - class_name: ins_ndt_fdie_test::Echo
    name: second
    params: {solution_name: second}
)";

}  // namespace

TEST(PluginLoader, LoadsAModuleAndCreatesItsClassByName) {
  PluginBase::Ptr p = createPlugin("ins_ndt_fdie::GnssOnly", "libins_ndt_fdie_gnss_only.so");
  ASSERT_TRUE(p);
  EXPECT_STREQ(p->GetRuntimeClass()->className, "ins_ndt_fdie::GnssOnly");
  EXPECT_TRUE(p->GetRuntimeClass()->derivedFrom(CLASS_ID(PluginBase)));
}

TEST(PluginLoader, WrongClassNameNamesClassAndModule) {
  const std::string e = loadErrorOf("ins_ndt_fdie::GnssOnlyy", "libins_ndt_fdie_gnss_only.so");
  EXPECT_NE(e.find("ins_ndt_fdie::GnssOnlyy"), std::string::npos) << e;
  EXPECT_NE(e.find("libins_ndt_fdie_gnss_only.so"), std::string::npos) << e;
}

TEST(PluginLoader, MissingModuleListsWhereItLooked) {
  const std::string e = loadErrorOf("ins_ndt_fdie::X", "libins_ndt_fdie_missing.so");
  EXPECT_NE(e.find("not found"), std::string::npos) << e;
  EXPECT_NE(e.find("INS_NDT_FDIE_PLUGIN_PATH"), std::string::npos) << e;
  EXPECT_NE(loadErrorOf("ins_ndt_fdie::X", "/nonexistent/libx.so").find("does not exist"),
            std::string::npos);
}

TEST(PluginLoader, ClassThatIsNotAPluginIsRejected) {
  const std::string e = loadErrorOf("ins_ndt_fdie_test::NotAPlugin", "");
  EXPECT_NE(e.find("is not an ins_ndt_fdie::PluginBase"), std::string::npos) << e;
  // The abstract base is not creatable: an error, never a null plugin.
  EXPECT_NE(loadErrorOf("ins_ndt_fdie::PluginBase", "").find("ins_ndt_fdie::PluginBase"),
            std::string::npos);
}

TEST(Pipeline, ChainsPluginsAndDeliversEveryEventInOrder) {
  Pipeline pipeline(PipelineConfig::fromYaml(yaml::FromText(kEchoChain), "inline.yaml"));
  ASSERT_EQ(pipeline.plugins().size(), 2u);
  ins_ndt_fdie_test::VectorSource source(imuMessages(50));
  pipeline.run(source);
  const auto& solutions = pipeline.recorder().solutions();
  ASSERT_EQ(solutions.at("first").size(), 50u);
  ASSERT_EQ(solutions.at("second").size(), 50u);
  EXPECT_DOUBLE_EQ(solutions.at("first").back().state.position_enu_m.x(), 60.0);  // 10 + 50
  auto* second = dynamic_cast<ins_ndt_fdie_test::Echo*>(pipeline.plugins()[1].get());
  ASSERT_NE(second, nullptr);
  EXPECT_TRUE(std::is_sorted(second->stamps_seen.begin(), second->stamps_seen.end()));
  EXPECT_TRUE(second->end_of_data_seen);
  EXPECT_EQ(pipeline.deliveredByRole().at("/imu"), 50u);
}

TEST(PipelineConfig, RejectsBadFilesWithFileAndKey) {
  auto errorOf = [](const std::string& text) -> std::string {
    try {
      PipelineConfig::fromYaml(yaml::FromText(text), "bad.yaml");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  const std::string base = "name: x\nsolutions: {primary: a}\n";
  const std::string plugin = "plugins:\n  - {class_name: ins_ndt_fdie_test::Echo}\n";
  EXPECT_EQ(errorOf(base + plugin), "");
  EXPECT_NE(errorOf(base + plugin + "extra: 1\n").find("unknown key 'extra'"), std::string::npos);
  EXPECT_NE(errorOf(base).find("'plugins' is required"), std::string::npos);
  EXPECT_NE(errorOf("name: x\n" + plugin).find("solutions.primary"), std::string::npos);
  EXPECT_NE(errorOf(base + "plugins:\n  - {module: a.so}\n").find("'class_name' is required"),
            std::string::npos);
  EXPECT_NE(errorOf(base + plugin + "inputs: {topics: {lidr: /x}}\n").find("unknown key 'lidr'"),
            std::string::npos);
  EXPECT_NE(errorOf(base + plugin + "inputs: {reorder_window_s: -1}\n").find("reorder_window_s"),
            std::string::npos);
  EXPECT_NE(errorOf(base + plugin + "inputs: {topics: {imu: /i}, required: [lidar]}\n")
                .find("role 'lidar' has no entry"),
            std::string::npos);
  EXPECT_NE(errorOf(base + "plugins:\n  - {class_name: A, params: {file: nope.yaml}}\n")
                .find("nope.yaml"),
            std::string::npos);
}

TEST(Pipeline, PluginParamErrorsNameThePlugin) {
  const std::string text = std::string(kEchoChain) + "";
  yaml y = yaml::FromText(
      "name: x\nsolutions: {primary: a}\nplugins:\n"
      "  - {class_name: ins_ndt_fdie_test::Echo, name: echo1, params: {offset: 3}}\n");
  try {
    Pipeline p(PipelineConfig::fromYaml(y, "bad.yaml"));
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("echo1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("unknown key(s) {offset}"), std::string::npos) << msg;
  }
}

TEST(Pipeline, ShippedGnssOnlyPipelineLoads) {
  const auto config =
      PipelineConfig::fromFile(test::sourceDir() + "/launch_cfg/pipelines/gnss_only.yaml");
  EXPECT_EQ(config.primary_solution, "gnss_only");
  ASSERT_EQ(config.plugins.size(), 1u);
  EXPECT_EQ(config.plugins[0].params["min_fix_status"].as<std::string>(), "single");
  Pipeline pipeline(config);
  EXPECT_EQ(pipeline.plugins()[0]->name(), "gnss_only");
}
