/** @brief The pipeline graph: `observes` lists, cycles delivered once each, runaway cascades. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/pipeline.h>

#include "echo_plugin.h"
#include "relay_plugin.h"

using namespace ins_ndt_fdie;
using ins_ndt_fdie_test::Relay;
using mrpt::containers::yaml;

namespace {

std::vector<SensorMessage> imuMessages(int count) {
  std::vector<SensorMessage> out;
  for (int i = 0; i < count; ++i) {
    ImuSample s;
    s.t = 100.0 + 0.01 * i;
    out.push_back({"/imu", s});
  }
  return out;
}

const std::string kHeader = "name: graph\nsolutions: {primary: fde}\nplugins:\n";

/** filter -> matcher -> FDE -> filter, as the LiDAR-aided EKF connects them. */
const std::string kFeedbackCycle = kHeader + R"(
  - {class_name: ins_ndt_fdie_test::Relay, name: filter, observes: [sensors, fde],
     params: {on: imu, emit: nav_state}}
  - {class_name: ins_ndt_fdie_test::Relay, name: matcher, observes: [filter],
     params: {on: nav_state, emit: scan_match}}
  - {class_name: ins_ndt_fdie_test::Relay, name: fde, observes: [matcher],
     params: {on: scan_match, emit: nav_solution}}
)";

Relay& relay(Pipeline& pipeline, size_t index) {
  return dynamic_cast<Relay&>(*pipeline.plugins().at(index));
}

std::string configErrorOf(const std::string& text) {
  try {
    PipelineConfig::fromYaml(yaml::FromText(text), "graph.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PipelineGraph, DefaultObservesTheSensorsAndEveryEarlierPlugin) {
  const auto config = PipelineConfig::fromYaml(yaml::FromText(kHeader + R"(
  - {class_name: ins_ndt_fdie_test::Echo, name: a}
  - {class_name: ins_ndt_fdie_test::Echo, name: b}
  - {class_name: ins_ndt_fdie_test::Echo, name: c, observes: [b]}
  - {class_name: ins_ndt_fdie_test::Echo, name: d}
)"),
                                               "graph.yaml");
  EXPECT_EQ(config.plugins[0].observes, std::vector<std::string>({"sensors"}));
  EXPECT_EQ(config.plugins[1].observes, std::vector<std::string>({"sensors", "a"}));
  EXPECT_EQ(config.plugins[2].observes, std::vector<std::string>({"b"}));
  EXPECT_EQ(config.plugins[3].observes, std::vector<std::string>({"sensors", "a", "b", "c"}));
}

TEST(PipelineGraph, FeedbackCycleDeliversEachEventOnceBeforeTheNextInput) {
  Pipeline pipeline(PipelineConfig::fromYaml(yaml::FromText(kFeedbackCycle), "graph.yaml"));
  ins_ndt_fdie_test::VectorSource source(imuMessages(20));
  pipeline.run(source);
  Relay& filter = relay(pipeline, 0);
  Relay& matcher = relay(pipeline, 1);
  Relay& fde = relay(pipeline, 2);
  ASSERT_EQ(filter.imu_seen.size(), 20u);
  EXPECT_EQ(matcher.nav_states_seen.size(), 20u);
  EXPECT_EQ(fde.scan_matches_seen.size(), 20u);
  ASSERT_EQ(filter.solutions_seen.size(), 20u);  // the feedback, once per input
  // The feedback of input k reaches the filter before input k + 1, never inside a handler.
  for (size_t k = 0; k < 20; ++k) {
    EXPECT_EQ(filter.log[2 * k], "imu@" + std::to_string(100.0 + 0.01 * k));
    EXPECT_EQ(filter.log[2 * k + 1], "nav_solution@" + std::to_string(100.0 + 0.01 * k));
  }
  EXPECT_EQ(filter.max_depth, 1);
  EXPECT_EQ(matcher.max_depth, 1);
  EXPECT_TRUE(matcher.imu_seen.empty());  // it observes the filter only, not the sensors
  // Every plugin learns of the end of data once, whatever it observes.
  EXPECT_EQ(filter.end_of_data_seen, 1);
  EXPECT_EQ(matcher.end_of_data_seen, 1);
  EXPECT_EQ(fde.end_of_data_seen, 1);
  EXPECT_EQ(pipeline.publishedByPlugin().at("fde"), 20u);
  EXPECT_EQ(pipeline.recorder().solutions().at("fde").size(), 20u);
}

TEST(PipelineGraph, CascadeThatNeverSettlesIsAnErrorNamingThePlugins) {
  Pipeline pipeline(PipelineConfig::fromYaml(yaml::FromText(kHeader + R"(
  - {class_name: ins_ndt_fdie_test::Relay, name: starter, params: {on: imu, emit: nav_state}}
  - {class_name: ins_ndt_fdie_test::Relay, name: ping, observes: [starter, pong],
     params: {on: nav_state, emit: nav_state}}
  - {class_name: ins_ndt_fdie_test::Relay, name: pong, observes: [ping],
     params: {on: nav_state, emit: nav_state}}
)"),
                                             "graph.yaml"));
  ins_ndt_fdie_test::VectorSource source(imuMessages(3));
  try {
    pipeline.run(source);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("graph.yaml"), std::string::npos) << message;
    EXPECT_NE(message.find("does not settle"), std::string::npos) << message;
    EXPECT_NE(message.find("'ping'"), std::string::npos) << message;
    EXPECT_NE(message.find("'pong'"), std::string::npos) << message;
  }
  EXPECT_EQ(relay(pipeline, 1).max_depth, 1);  // queued, not recursed
}

struct BadGraph {
  std::string plugins;   ///< the plugins list of the file
  std::string expected;  ///< part of the error message
};

class PipelineGraphErrors : public ::testing::TestWithParam<BadGraph> {};

TEST_P(PipelineGraphErrors, NameTheFileAndKey) {
  const std::string error = configErrorOf(kHeader + GetParam().plugins);
  EXPECT_NE(error.find("graph.yaml"), std::string::npos) << error;
  EXPECT_NE(error.find(GetParam().expected), std::string::npos) << error;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PipelineGraphErrors,
    ::testing::Values(
        BadGraph{"  - {class_name: A, name: a, observes: [a]}\n", "cannot observe itself"},
        BadGraph{"  - {class_name: A, name: a, observes: [sensors, b]}\n",
                 "plugins[0].observes: unknown node 'b'"},
        BadGraph{"  - {class_name: A, name: a}\n  - {class_name: A, name: a}\n",
                 "plugins[1].name: 'a' is the name of an earlier plugin"},
        BadGraph{"  - {class_name: A, name: sensors}\n", "names the data source"},
        BadGraph{"  - {class_name: A, name: a, observes: [sensors, sensors]}\n", "listed twice"},
        BadGraph{"  - {class_name: A, name: a, observes: sensors}\n",
                 "plugins[0].observes: expected a list"}));
