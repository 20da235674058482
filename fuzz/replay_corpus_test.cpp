/**
 * @brief Replays every fuzz corpus (fuzz/corpus/<harness>: seeds and the inputs the fuzzer
 * kept; fuzz/regressions/<harness>: inputs that once crashed) through its harness: a crash,
 * a sanitizer report or an unexpected exception fails the test.
 */
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

#include "fuzz_target.h"

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kHarnesses = {"pointcloud2",   "velodyne",   "rawlog",
                                             "bag",           "navsatfix",  "pipeline_yaml",
                                             "scenario_yaml", "params_yaml"};

std::vector<fs::path> inputsOf(const std::string& harness) {
  std::vector<fs::path> files;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(INS_NDT_FDIE_SOURCE_DIR) / "fuzz" / kind / harness;
    if (!fs::is_directory(dir)) continue;
    for (const auto& f : fs::directory_iterator(dir))
      if (f.is_regular_file()) files.push_back(f.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<uint8_t> bytesOf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
}

class FuzzCorpus : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST(FuzzCorpus, EveryHarnessIsReplayed) {
  std::vector<std::string> registered;
  for (const auto& [name, function] : ins_ndt_fdie::fuzz::registry()) registered.push_back(name);
  std::vector<std::string> listed = kHarnesses;
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(registered, listed);
}

TEST_P(FuzzCorpus, EveryInputRunsThroughItsHarness) {
  const auto function = ins_ndt_fdie::fuzz::registry().at(GetParam());
  const std::vector<fs::path> inputs = inputsOf(GetParam());
  ASSERT_FALSE(inputs.empty()) << "no corpus for " << GetParam();
  for (const fs::path& input : inputs) {
    SCOPED_TRACE(input.string());
    const std::vector<uint8_t> bytes = bytesOf(input);
    EXPECT_EQ(function(bytes.data(), bytes.size()), 0);
  }
  std::cout << GetParam() << ": " << inputs.size() << " inputs replayed\n";
}

INSTANTIATE_TEST_SUITE_P(Harnesses, FuzzCorpus, ::testing::ValuesIn(kHarnesses),
                         [](const auto& info) { return info.param; });
