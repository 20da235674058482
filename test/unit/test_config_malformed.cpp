/** @brief Pipeline files whose values have the wrong shape are ConfigErrors (found by fuzzing). */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/pipeline.h>

using namespace ins_ndt_fdie;

namespace {

std::string errorOf(const std::string& text) {
  try {
    PipelineConfig::fromYaml(mrpt::containers::yaml::FromText(text), "p.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PipelineConfigShapes, AMapWhereARoleOrTopicIsExpectedIsAConfigError) {
  const std::string base = "name: p\nsolutions: {primary: x}\nplugins: []\n";
  EXPECT_NE(errorOf(base + "inputs: {topics: {imu: /imu}, required: [{imu: 1}]}\n")
                .find("p.yaml: a value has the wrong form"),
            std::string::npos);
  EXPECT_NE(errorOf(base + "inputs: {topics: {imu: {a: 1}}}\n").find("p.yaml"), std::string::npos);
}
