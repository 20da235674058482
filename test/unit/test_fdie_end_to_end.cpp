/** @brief End to end against INS/GNSS+FI: the Table 6 row (smoke drive), the LiDAR-aided EKF
 * (loop). */
#include <scenario.h>
#include <sim_source.h>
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

/**
 * The whole pipeline (filter -> matcher with the FDI -> FDE) on the 13 s smoke drive. The
 * INS/GNSS+FI prior stays above the matcher's start limits for this short drive, so the window
 * never starts (every scan prior_uncertain) and the FDE must fall back to INS/GNSS+FI on every
 * scan: the Table 6 row may not be worse than INS/GNSS+FI (1 % margin: it is evaluated at the
 * scan epochs) and every scan the matcher published has a decision.
 */
TEST(FdieEndToEnd, TheTable6RowIsNotWorseThanInsGnssFiOnTheSmokeDrive) {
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
  EXPECT_LE(fdie, 1.01 * baseline) << "INS/GNSS+FI " << baseline << " m, +NDT+FDI+FDE " << fdie;
  const HealthReport matcher = pipeline.plugins()[1]->health();
  const HealthReport arbitrator = pipeline.plugins().back()->health();
  const int scans = std::stoi(arbitrator.values.at("scans"));
  EXPECT_GT(scans, 50);
  EXPECT_LE(scans, std::stoi(matcher.values.at("scans_in")));
  EXPECT_EQ(std::stoi(arbitrator.values.at("chose_ins_gnss")) +
                std::stoi(arbitrator.values.at("chose_ins_gnss_lidar")) +
                std::stoi(arbitrator.values.at("chose_none")) +
                std::stoi(arbitrator.values.at("scans_without_nav_state")),
            scans);
}

/**
 * The LiDAR-aided EKF (ins_gnss_lidar.yaml, the shipped primary) on the first 160 s of the
 * default loop: open sky, the feature-poor road, an intersection with traffic, a canyon and the
 * tunnel. The NDT window starts once the prior settles (~25 s after the start), so about 100 s
 * are aided. The aided filter must be clearly better than INS/GNSS+FI of the same run (which
 * admits the canyon's NLOS fixes), and its registrations must have been fused.
 */
TEST(AidedEkfEndToEnd, TheAidedFilterIsBetterThanInsGnssFiOnTheFirst160sOfTheLoop) {
  const std::string dir = test::sourceDir() + "/launch_cfg";
  const PipelineConfig config = PipelineConfig::fromFile(dir + "/pipelines/ins_gnss_lidar.yaml");
  sim::Scenario scenario = sim::loadScenario(dir + "/scenarios/urban_loop.yaml");
  scenario.header.duration_s = 160.0;
  sim::SimSource source(sim::Simulation(scenario), sim::SimSourceOptions::forTopics(config.topics));
  Pipeline pipeline(config, "", source.staticTransforms());
  pipeline.run(source, {});
  ASSERT_TRUE(pipeline.context().datum.isSet());
  const Trajectory truth = sim::truthReference(source.simulation(), 100.0);
  const double baseline = rmse2d(pipeline, truth, "ins_gnss_fi");
  const double aided = rmse2d(pipeline, truth, "ins_gnss_lidar");
  RecordProperty("ins_gnss_fi_rmse_2d_m", std::to_string(baseline));
  RecordProperty("ins_gnss_lidar_rmse_2d_m", std::to_string(aided));
  std::printf("[ measured ] 2D RMSE over 160 s: INS/GNSS+FI %.3f m, LiDAR-aided %.3f m\n", baseline,
              aided);
  EXPECT_LT(aided, 0.8 * baseline) << "INS/GNSS+FI " << baseline << " m, aided " << aided;
  const HealthReport filter = pipeline.plugins().front()->health();
  EXPECT_GT(std::stoi(filter.values.at("lidar_motions_fused")), 300);
}

}  // namespace
}  // namespace ins_ndt_fdie
