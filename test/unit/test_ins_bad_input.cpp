/** @brief Unit tests of the filter core on bad input: outliers, gaps, NaN, missing status. */
#include "ins_filter_test_support.h"

#include <error_state_ekf.h>
#include <gnss_generator.h>
#include <imu_generator.h>
#include <ins_gnss_core.h>
#include <kinematic_trajectory.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace ins_ndt_fdie {
namespace {

using namespace ins_ndt_fdie::ins_test;

TEST(ErrorStateEkfBadInputTest, HorizontalVerticalTestKeepsTheHorizontalOfAHeightOutlier) {
  const sim::SplineTrajectory loop =
      sim::SplineTrajectory::rectangleLoop(0.0, 300.0, 150.0, 10.0, 2);
  SimulatedDrive drive = simulateLoop(40.0, 9, 1.0, nominalGnss(), loop);
  for (sim::GnssEpoch& e : drive.gnss)
    if (std::abs(e.fix.t - 30.0) < 1e-9) e.fix.height_m += 50.0;  // an NLOS height jump
  const auto decisions_at_30s = [&](const std::string& test) {
    ins::InsGnssParams params = tacticalParams();
    params.gnss_position_test = test;
    ins::InsGnssCore core(params);
    core.setDatum(kDatum);
    core.initializeFromReference(loop.at(0.0).navState());
    feedInOrder(core, drive.imu, drive.gnss, true);
    std::map<ins::UpdateKind, bool> accepted;
    for (const ins::UpdateDecision& d : core.decisions())
      if (std::abs(d.t - 30.0) < 1e-9 && d.kind != ins::UpdateKind::kGnssVelocity)
        accepted[d.kind] = d.accepted;
    return accepted;
  };
  const auto joint = decisions_at_30s("joint");
  ASSERT_EQ(joint.count(ins::UpdateKind::kGnssPosition), 1u);
  EXPECT_FALSE(joint.at(ins::UpdateKind::kGnssPosition));  // the whole fix is lost
  const auto split = decisions_at_30s("horizontal_vertical");
  ASSERT_EQ(split.count(ins::UpdateKind::kGnssHorizontal), 1u);
  EXPECT_TRUE(split.at(ins::UpdateKind::kGnssHorizontal));
  EXPECT_FALSE(split.at(ins::UpdateKind::kGnssVertical));
}

TEST(ErrorStateEkfBadInputTest, FarAwayFixIsIsolatedNotFused) {
  const sim::SplineTrajectory loop =
      sim::SplineTrajectory::rectangleLoop(0.0, 300.0, 150.0, 10.0, 2);
  SimulatedDrive drive = simulateLoop(60.0, 7, 1.0, nominalGnss(), loop);
  // Epoch 30 s: 1000 km to the north (about 9 degrees of latitude).
  for (sim::GnssEpoch& e : drive.gnss) {
    if (std::abs(e.fix.t - 30.0) < 1e-9) e.fix.latitude_deg += 1000e3 / 111e3;
  }
  ins::InsGnssCore core(tacticalParams());
  core.setDatum(kDatum);
  core.initializeFromReference(loop.at(0.0).navState());
  double jump_m = 0.0;
  Eigen::Vector3d before_fix = Eigen::Vector3d::Zero();
  feedInOrder(core, drive.imu, drive.gnss, true, [&](const ImuSample& s) {
    if (std::abs(s.t - 29.99) < 1e-6) before_fix = core.navState()->position_enu_m;
    if (std::abs(s.t - 30.01) < 1e-6)
      jump_m = (core.navState()->position_enu_m - before_fix).norm();
  });
  int far_rejected = 0, accepted_positions = 0;
  for (const ins::UpdateDecision& d : core.decisions()) {
    if (d.kind != ins::UpdateKind::kGnssPosition) continue;
    if (std::abs(d.t - 30.0) < 1e-9) {
      EXPECT_FALSE(d.accepted);
      EXPECT_EQ(d.reason, ins::DecisionReason::kRejectedChi2);
      EXPECT_GT(d.lambda, 1e6);
      ++far_rejected;
    } else if (d.accepted) {
      ++accepted_positions;
    }
  }
  EXPECT_EQ(far_rejected, 1);
  EXPECT_GE(accepted_positions, 55);
  EXPECT_LT(jump_m, 0.5);  // 20 ms of motion at 10 m/s, no jump toward the fault
  const sim::TrajectorySample truth = loop.at(core.navState()->t);
  EXPECT_LT((core.navState()->position_enu_m - truth.position_enu_m).norm(), 2.0);
}

TEST(ErrorStateEkfBadInputTest, ImuGapPropagatesWithWarningCount) {
  const sim::StraightLineTrajectory line(0.0, 20.0, {0.0, 0.0, 0.0}, 0.2, 0.0, 0.0, 10.0, 0.0);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  ins::InsGnssCore core(tacticalParams());
  core.setDatum(kDatum);
  core.initializeFromReference(line.at(0.0).navState());
  for (int k = 1; k <= 1000; ++k) {
    if (k > 400 && k < 450) continue;  // 0.5 s without IMU data
    core.processImu(generator.idealSample(line.at(k * 0.01)));
  }
  EXPECT_EQ(core.counters().imu_gaps, 1);
  ASSERT_TRUE(core.isInitialized());
  EXPECT_NEAR(core.insState().t, 10.0, 1e-9);
  EXPECT_LT((core.navState()->position_enu_m - line.at(10.0).position_enu_m).norm(), 0.05);
}

TEST(ErrorStateEkfBadInputTest, NanAndBackwardsSamplesSkippedAndCounted) {
  const sim::StraightLineTrajectory still(0.0, 20.0, {0.0, 0.0, 0.0}, 0.2, 0.0, 0.0, 0.0, 0.0);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  ins::InsGnssCore core(tacticalParams());
  core.setDatum(kDatum);
  core.initializeFromReference(still.at(0.0).navState());
  for (int k = 1; k <= 500; ++k) {
    ImuSample s = generator.idealSample(still.at(k * 0.01));
    if (k == 100) s.specific_force_mps2.x() = std::numeric_limits<double>::quiet_NaN();
    if (k == 200) s.angular_rate_radps.z() = std::numeric_limits<double>::infinity();
    core.processImu(s);
    if (k == 300) core.processImu(generator.idealSample(still.at(2.5)));   // backwards
    if (k == 301) core.processImu(generator.idealSample(still.at(3.01)));  // duplicate
  }
  EXPECT_EQ(core.counters().imu_nonfinite_skipped, 2);
  EXPECT_EQ(core.counters().imu_backwards_skipped, 2);
  EXPECT_EQ(core.counters().imu_samples, 498);
  EXPECT_TRUE(ins::isFinite(core.insState()));
  EXPECT_LT((core.navState()->position_enu_m - still.at(5.0).position_enu_m).norm(), 0.01);
}

TEST(ErrorStateEkfBadInputTest, FixWithoutStatusIgnoredAndUnknownCovarianceUsesDefault) {
  const sim::StraightLineTrajectory line(0.0, 20.0, {0.0, 0.0, 0.0}, 0.2, 0.0, 0.0, 10.0, 0.0);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  sim::GnssGenerator gnss(kDatum, nominalGnss());
  std::vector<sim::GnssEpoch> epochs = gnss.generate(line, 0.0, 5.0);
  epochs[10].fix.status = GnssFixStatus::kNoFix;
  epochs[20].fix.covariance_known = false;
  epochs[30].fix.latitude_deg = std::numeric_limits<double>::quiet_NaN();
  ins::InsGnssCore core(tacticalParams());
  core.setDatum(kDatum);
  core.initializeFromReference(line.at(0.0).navState());
  std::vector<ImuSample> imu;
  for (int k = 1; k <= 500; ++k) imu.push_back(generator.idealSample(line.at(k * 0.01)));
  feedInOrder(core, imu, epochs, false);
  EXPECT_EQ(core.counters().fixes_without_status_ignored, 1);
  EXPECT_EQ(core.counters().fixes_default_covariance, 1);
  EXPECT_EQ(core.counters().fixes_nonfinite_skipped, 1);
  int position_decisions = 0;
  for (const ins::UpdateDecision& d : core.decisions()) {
    position_decisions += d.kind == ins::UpdateKind::kGnssPosition;
  }
  EXPECT_EQ(position_decisions, static_cast<int>(epochs.size()) - 2);
}

TEST(ErrorStateEkfBadInputTest, NanStateDetectedAndReinitialized) {
  const sim::StraightLineTrajectory line(0.0, 20.0, {0.0, 0.0, 0.0}, 0.2, 0.0, 0.0, 10.0, 0.0);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  ins::InsGnssCore core(tacticalParams());
  core.setDatum(kDatum);
  core.initializeFromReference(line.at(0.0).navState());
  std::vector<ins::DivergenceReport> reports;
  core.setDivergenceHook([&](const ins::DivergenceReport& r) { reports.push_back(r); });
  for (int k = 1; k <= 300; ++k) {
    if (k == 150) core.nominalStateForTesting().velocity_ned_mps.x() = std::nan("");
    core.processImu(generator.idealSample(line.at(k * 0.01)));
  }
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].reason, "nonfinite_state");
  EXPECT_TRUE(reports[0].recovered);
  EXPECT_EQ(core.counters().divergences, 1);
  EXPECT_EQ(core.counters().reinitializations, 1);
  EXPECT_TRUE(core.isInitialized());
  EXPECT_TRUE(ins::isFinite(core.insState()));
  EXPECT_TRUE(core.navState()->covariance.allFinite());
}

}  // namespace
}  // namespace ins_ndt_fdie
