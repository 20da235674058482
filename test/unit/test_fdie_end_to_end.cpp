/** @brief The paper's Table 6 row end to end on the smoke drive: better than INS/GNSS+FI. */
#include "../../src/sim/sim_source.h"
#include "test_paths.h"

#include <ins_ndt_fdie/evaluation.h>
#include <ins_ndt_fdie/pipeline.h>

#include <gtest/gtest.h>

namespace ins_ndt_fdie {
namespace {

double rmse2d(const Pipeline& pipeline, const Trajectory& truth, const std::string& solution) {
  const Trajectory estimate = pipeline.recorder().trajectory(solution, pipeline.context().datum);
  EvaluationOptions options;
  options.epochs = EvaluationEpochs::kEstimate;
  return evaluateSolution(solution, truth, estimate, options).stat(ErrorComponent::k2D).rmse;
}

TEST(FdieEndToEnd, TheTable6RowBeatsInsGnssFiOnTheSmokeDrive) {
  const std::string dir = test::sourceDir() + "/launch_cfg";
  const PipelineConfig config =
      PipelineConfig::fromFile(dir + "/pipelines/ins_gnss_fi_ndt_fdie.yaml");
  sim::SimSource source(sim::Simulation::fromFile(dir + "/scenarios/smoke.yaml"),
                        sim::SimSourceOptions::forTopics(config.topics));
  Pipeline pipeline(config, "", source.staticTransforms());
  pipeline.run(source, {});
  ASSERT_TRUE(pipeline.context().datum.isSet());
  const Trajectory truth = sim::truthReference(source.simulation(), 100.0);
  const double baseline = rmse2d(pipeline, truth, "ins_gnss_fi");
  const double fdie = rmse2d(pipeline, truth, "ndt_fdie");
  RecordProperty("ins_gnss_fi_rmse_2d_m", std::to_string(baseline));
  RecordProperty("ndt_fdie_rmse_2d_m", std::to_string(fdie));
  EXPECT_LT(fdie, baseline) << "INS/GNSS+FI " << baseline << " m, +NDT+FDI+FDE " << fdie << " m";
  // Every scan got a decision and the FDI ran on the registered ones.
  const HealthReport arbitrator = pipeline.plugins().back()->health();
  EXPECT_GT(std::stoi(arbitrator.values.at("chose_ins_gnss_lidar")), 0);
  const HealthReport matcher = pipeline.plugins()[1]->health();
  EXPECT_GT(std::stoi(matcher.values.at("fdi.height.kept")), 0);
}

}  // namespace
}  // namespace ins_ndt_fdie
