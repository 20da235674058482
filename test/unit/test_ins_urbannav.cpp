/** @brief `bench ins_urbannav` on the first 120 s: fault isolation is not worse than none. */
#include "test_paths.h"

#include <ins_ndt_fdie/evaluation.h>
#include <ins_ndt_fdie/trajectory.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace ins_ndt_fdie;
namespace fs = std::filesystem;

TEST(InsUrbannavBench, FaultIsolationIsNotWorseOnAnyAxisOverTheFirst120s) {
  const std::string data = test::sharedDataDir() + "/real/urbannav_hk_tst";
  if (!test::exists(data + "/fix.bag")) GTEST_SKIP() << "shared data absent: " << data;
  const fs::path out =
      fs::temp_directory_path() / ("ins_ndt_fdie_urbannav_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string command = test::programPath() + " bench ins_urbannav --data " + data +
                              " --pipeline " + test::sourceDir() +
                              "/launch_cfg/pipelines/ins_gnss_fi_tactical.yaml --duration-s 120"
                              " --initial-state-from-reference --quiet --out " +
                              out.string() + " > " +
                              (fs::temp_directory_path() / "ins_urbannav_test.log").string() +
                              " 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << std::ifstream((fs::temp_directory_path() / "ins_urbannav_test.log").string()).rdbuf();

  const Trajectory reference = readTrajectoryCsv(data + "/reference.csv");
  const auto evaluate = [&](const std::string& name) {
    return evaluateSolution(name, reference,
                            readTrajectoryCsv((out / ("trajectory_" + name + ".csv")).string()));
  };
  const SolutionEvaluation fi = evaluate("ins_gnss_fi"), no_fi = evaluate("ins_gnss");
  const SolutionEvaluation gnss = evaluate("gnss_only"), rts = evaluate("rts");
  // The 10 Hz solutions are scored at the 1 Hz reference epochs (exact, no reference chord).
  EXPECT_EQ(fi.evaluated_at, EvaluationEpochs::kReference);
  EXPECT_GT(fi.epochs.size(), 110u);
  for (size_t c = 0; c < kErrorComponentCount; ++c) {
    const auto component = static_cast<ErrorComponent>(c);
    EXPECT_LE(fi.stat(component).rmse, no_fi.stat(component).rmse) << toString(component);
  }
  EXPECT_LT(fi.stat(ErrorComponent::k2D).max, no_fi.stat(ErrorComponent::k2D).max);
  // In 3D the filter beats the fixes it is fed (their heights are metres off). Smoothing gains
  // nothing on these 120 s, whose fix errors are biases correlated over tens of seconds (the
  // smoother spreads them backwards as if white): measured at the reference epochs RTS 2D
  // 3.98 m vs forward 3.93-3.96 m (it gained 0.02 m only against the chord-interpolated
  // reference); over the whole drive it gains 0.3 m (bench/results/ins_urbannav_hk.md). So
  // here: no more than 2% worse.
  EXPECT_LT(fi.stat(ErrorComponent::k3D).rmse, gnss.stat(ErrorComponent::k3D).rmse);
  EXPECT_LE(rts.stat(ErrorComponent::k2D).rmse, 1.02 * fi.stat(ErrorComponent::k2D).rmse);
  fs::remove_all(out);
}
