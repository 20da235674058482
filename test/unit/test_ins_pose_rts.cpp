/** @brief Unit tests of the pose update, the filter params and the RTS smoother. */
#include "ins_filter_test_support.h"

#include <error_state_ekf.h>
#include <frame_boundary.h>
#include <gnss_generator.h>
#include <imu_generator.h>
#include <ins_gnss_core.h>
#include <kinematic_trajectory.h>
#include <rts_smoother.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace ins_ndt_fdie {
namespace {

using namespace ins_ndt_fdie::ins_test;
using ins::CovarianceMatrix;

TEST(ErrorStateEkfPoseTest, FusePoseCorrectsLateAndGatesFarPoses) {
  const sim::StraightLineTrajectory line(0.0, 20.0, {0.0, 0.0, 0.0}, 0.2, 0.0, 0.0, 10.0, 0.0);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  ins::InsGnssCore core(tacticalParams());
  core.setDatum(kDatum);
  NavState start = line.at(0.0).navState();
  start.position_enu_m.x() += 2.0;  // 2 m wrong, within the 5 m initial sigma
  core.initializeFromReference(start);
  const Eigen::Matrix<double, 6, 6> covariance =
      (Eigen::Matrix<double, 6, 1>() << 0.01, 0.01, 0.01, 1e-6, 1e-6, 1e-6).finished().asDiagonal();
  for (int k = 1; k <= 300; ++k) {
    core.processImu(generator.idealSample(line.at(k * 0.01)));
    if (k == 100) {  // a LiDAR pose of 0.95 s arriving at 1.00 s (50 ms latency)
      const sim::TrajectorySample truth = line.at(0.95);
      core.fusePose(0.95, truth.position_enu_m, truth.q_enu_from_flu, covariance);
    }
    if (k == 200) {  // 100 m off: isolated
      const sim::TrajectorySample truth = line.at(2.0);
      core.fusePose(2.0, truth.position_enu_m + Eigen::Vector3d(100.0, 0.0, 0.0),
                    truth.q_enu_from_flu, covariance);
    }
  }
  std::vector<ins::UpdateDecision> poses;
  for (const ins::UpdateDecision& d : core.decisions()) {
    if (d.kind == ins::UpdateKind::kPose) poses.push_back(d);
  }
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_TRUE(poses[0].accepted);
  EXPECT_EQ(poses[0].dim, 6);
  EXPECT_FALSE(poses[1].accepted);
  EXPECT_LT((core.navState()->position_enu_m - line.at(3.0).position_enu_m).norm(), 0.3);
}

TEST(InsStateHistoryTest, KeepsExactlyItsSpanForLateMeasurements) {
  const sim::StraightLineTrajectory line(0.0, 60.0, {0.0, 0.0, 0.0}, 0.2, 0.0, 0.0, 10.0, 0.0);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  ins::InsGnssParams params = tacticalParams();
  params.state_history_s = 2.0;
  ins::InsGnssCore core(params);
  core.setDatum(kDatum);
  core.initializeFromReference(line.at(0.0).navState());
  size_t served_at_span = 0;
  for (int k = 1; k <= 5000; ++k) {  // 50 s: 25 spans
    const double t = k * 0.01;
    core.processImu(generator.idealSample(line.at(t)));
    // Nothing older than the span is kept (the memory bound) ...
    ASSERT_FALSE(core.insStateAt(t - params.state_history_s - 1e-6).has_value()) << "t=" << t;
    // ... and, once the filter has run for longer than the span, everything within it is
    // (the oldest sample kept is less than one IMU step inside the span), interpolated.
    if (t < params.state_history_s + 0.5) continue;
    const double oldest_served_t = t - params.state_history_s + 0.011;
    const std::optional<InsState> old = core.insStateAt(oldest_served_t);
    ASSERT_TRUE(old.has_value()) << "t=" << t;
    EXPECT_NEAR(old->t, oldest_served_t, 1e-9);
    ++served_at_span;
  }
  EXPECT_GT(served_at_span, 4400u);
}

/** Counts the fields a Params visit() lists and checks each default is inside its range. */
struct CheckingVisitor {
  std::set<std::string> keys;
  std::vector<std::string> problems;
  void note(const std::string& key) {
    if (!keys.insert(key).second) problems.push_back("duplicate " + key);
  }
  void number(const std::string& key, double& value, double min_value, double max_value) {
    note(key);
    if (!(value >= min_value && value <= max_value)) problems.push_back("out of range " + key);
  }
  void integer(const std::string& key, int& value, int min_value, int max_value) {
    note(key);
    if (value < min_value || value > max_value) problems.push_back("out of range " + key);
  }
  void boolean(const std::string& key, bool&) { note(key); }
  void text(const std::string& key, std::string&) { note(key); }
  void choice(const std::string& key, std::string& value, const std::vector<std::string>& allowed) {
    note(key);
    if (std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
      problems.push_back("bad choice " + key);
    }
  }
  void vector(const std::string& key, std::vector<double>& value, size_t length) {
    note(key);
    if (value.size() != length) problems.push_back("bad length " + key);
  }
};

TEST(ErrorStateEkfParamsTest, VisitListsEveryKeyOnceWithDefaultsInRange) {
  ins::InsGnssParams params;
  CheckingVisitor visitor;
  params.visit(visitor);
  EXPECT_TRUE(visitor.problems.empty()) << visitor.problems.front();
  EXPECT_GE(visitor.keys.size(), 70u);
  EXPECT_EQ(visitor.keys.count("fault_isolation_probability"), 1u);
}

// RTS smoother

TEST(RtsSmootherTest, PackedCovarianceRoundTrips) {
  CovarianceMatrix a = CovarianceMatrix::Random();
  a = a * a.transpose();
  a = 0.5 * (a + a.transpose()).eval();
  EXPECT_EQ(ins::unpackCovariance(ins::packCovariance(a)), a);
}

TEST(RtsSmootherTest, SmoothedRmseBelowForwardRmseOnSimulatedDrive) {
  const sim::SplineTrajectory loop =
      sim::SplineTrajectory::rectangleLoop(0.0, 300.0, 150.0, 10.0, 2);
  sim::GnssGeneratorParams gnss_params = nominalGnss();
  gnss_params.outages.push_back({60.0, 30.0});  // 30 s outage
  const SimulatedDrive drive = simulateLoop(150.0, 11, 1.0, gnss_params, loop);
  ins::InsGnssParams params = tacticalParams();
  params.store_forward_pass = true;
  params.state_history_s = 200.0;  // the whole drive: smoothedStateAt between epochs, below
  ins::InsGnssCore core(params);
  core.setDatum(kDatum);
  NavState start = loop.at(0.0).navState();
  start.position_enu_m += Eigen::Vector3d(1.0, -1.0, 0.5);  // a wrong start the smoother fixes
  core.initializeFromReference(start);
  feedInOrder(core, drive.imu, drive.gnss, true);
  const std::vector<ins::SmoothedEpoch> smoothed = core.smooth();
  const std::vector<ins::ForwardEpoch>& forward = core.forwardPass().epochs();
  ASSERT_EQ(smoothed.size(), forward.size());
  ASSERT_GT(forward.size(), 500u);
  const ins::MapFrame map(kDatum);
  double forward_sq = 0.0, smoothed_sq = 0.0, forward_outage_max = 0.0, smoothed_outage_max = 0.0;
  for (size_t k = 0; k < forward.size(); ++k) {
    const Eigen::Vector3d truth = loop.at(forward[k].t).position_enu_m;
    const double ef = (map.positionEnu(forward[k].updated) - truth).norm();
    const double es = (map.positionEnu(smoothed[k].state) - truth).norm();
    forward_sq += ef * ef;
    smoothed_sq += es * es;
    if (forward[k].t > 60.0 && forward[k].t < 90.0) {
      forward_outage_max = std::max(forward_outage_max, ef);
      smoothed_outage_max = std::max(smoothed_outage_max, es);
    }
  }
  const double forward_rmse = std::sqrt(forward_sq / forward.size());
  const double smoothed_rmse = std::sqrt(smoothed_sq / forward.size());
  std::printf(
      "[ measured ] 3D RMSE forward %.3f m, RTS %.3f m; max in 30 s outage forward %.3f m, RTS "
      "%.3f m\n",
      forward_rmse, smoothed_rmse, forward_outage_max, smoothed_outage_max);
  EXPECT_LT(smoothed_rmse, 0.8 * forward_rmse);
  EXPECT_LT(smoothed_outage_max, forward_outage_max);
  // Between epochs the smoothed correction is interpolated onto the forward state.
  const std::optional<InsState> mid = core.insStateAt(120.005);
  ASSERT_TRUE(mid.has_value());
  const InsState smoothed_mid = ins::smoothedStateAt(smoothed, *mid);
  EXPECT_LT((map.positionEnu(smoothed_mid) - loop.at(120.005).position_enu_m).norm(), 1.5);
}

}  // namespace
}  // namespace ins_ndt_fdie
