/** @brief Pipeline files whose values have the wrong shape are ConfigErrors (found by fuzzing). */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/pipeline.h>
#include <ins_ndt_fdie/yaml_text.h>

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

// YAML text that is not UTF-8: a ConfigError naming the first bad byte, before MRPT's parser
// (libfyaml loops forever on a directive line with such a byte: fuzz_scenario_yaml).

struct NotUtf8Case {
  std::string name;
  std::string text;
  size_t bad_byte;
};

class YamlTextNotUtf8 : public ::testing::TestWithParam<NotUtf8Case> {};

TEST_P(YamlTextNotUtf8, IsAConfigErrorNamingTheByte) {
  const auto& c = GetParam();
  try {
    parseYamlText(c.text, "s.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "s.yaml: not UTF-8 text (byte " + std::to_string(c.bad_byte) + ")");
  }
}

INSTANTIATE_TEST_SUITE_P(Bytes, YamlTextNotUtf8,
                         ::testing::Values(NotUtf8Case{"directive", "%# a\x9e b\nname: x\n", 4},
                                           NotUtf8Case{"overlong_slash", "# c \xc0\xaf\n", 4},
                                           NotUtf8Case{"surrogate", "key: \xed\xa0\x80\n", 5},
                                           NotUtf8Case{"beyond_unicode", "key: \xf4\x90\x80\x80\n",
                                                       5},
                                           NotUtf8Case{"cut_sequence", "key: caf\xc3", 8}),
                         [](const auto& info) { return info.param.name; });

TEST(YamlText, Utf8TextParses) {
  const auto y =
      parseYamlText("name: \xc3\xa9t\xc3\xa9  # 5 \xe2\x82\xac, \xf0\x9f\x9a\x97\n", "s.yaml");
  EXPECT_EQ(y["name"].as<std::string>(), "\xc3\xa9t\xc3\xa9");
}
