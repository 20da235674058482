/** @brief The FdieArbitrator module: loaded by name, fed NavStates and ScanMatches, its output. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/plugin_loader.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace ins_ndt_fdie {
namespace {

using mrpt::containers::yaml;

/** Publishes whatever the test hands it (the NDT matcher's and the INS filter's role). */
class Feeder : public mrpt::system::CObservable {
 public:
  void send(const mrpt::system::mrptEvent& e) const { publishEvent(e); }
};

/** Records what the plugin publishes. */
class Sink : public mrpt::system::CObserver {
 public:
  std::vector<NavSolution> solutions;
  std::vector<FdieDecision> decisions;
  std::vector<IntegrityStatus> integrity;
  std::vector<ScanMatchEvent> fed_back;

 protected:
  void OnEvent(const mrpt::system::mrptEvent& e) override {
    if (const auto* s = dynamic_cast<const NavSolutionEvent*>(&e)) solutions.push_back(s->solution);
    if (const auto* d = dynamic_cast<const FdieDecisionEvent*>(&e))
      decisions.push_back(d->decision);
    if (const auto* i = dynamic_cast<const IntegrityEvent*>(&e)) integrity.push_back(i->status);
    if (const auto* m = dynamic_cast<const ScanMatchEvent*>(&e)) fed_back.push_back(*m);
  }
};

NavState insAt(double t) {  // 10 m/s east, 5 m/s north; std 0.2 m, 0.1 m/s, 0.01 rad
  NavState s;
  s.t = t;
  s.position_enu_m = Eigen::Vector3d(100.0 + 10.0 * t, 200.0 + 5.0 * t, 10.0);
  s.velocity_enu_mps = Eigen::Vector3d(10.0, 5.0, 0.0);
  Eigen::Matrix<double, 9, 1> var;
  var << 0.04, 0.04, 0.04, 0.01, 0.01, 0.01, 1e-4, 1e-4, 1e-4;
  s.covariance = var.asDiagonal();
  return s;
}

ScanMatch ndtAt(double t, const Eigen::Vector3d& position) {
  ScanMatch m;
  m.t = t;
  m.body_in_map.translation() = position;
  m.matched = m.converged = true;
  m.reason = "converged";
  m.nvtl = 1.2;
  m.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;
  return m;
}

TEST(FdieArbitratorPlugin, PublishesTheFdeChoiceAtEachScan) {
  const auto plugin =
      createPlugin("ins_ndt_fdie::FdieArbitrator", "libins_ndt_fdie_fdie_arbitrator.so");
  plugin->initialize(yaml::FromText("nav_state_source: ins\nfde: {min_nvtl: 0.8}\n"),
                     PipelineContext{});
  Feeder feeder;
  Sink sink;
  plugin->observeBegin(feeder);
  sink.observeBegin(*plugin);

  NavState other = insAt(1.0);
  other.position_enu_m.x() += 50.0;  // another estimator's state: must be ignored
  feeder.send(NavStateEvent("ins", insAt(0.9)));
  feeder.send(NavStateEvent("gnss_only", other));  // in stamp order between the two
  feeder.send(NavStateEvent("ins", insAt(1.1)));

  // t = 1.0: INS interpolated at (110, 205, 10); NDT 0.1 m off: consistent -> the NDT pose.
  feeder.send(ScanMatchEvent("ndt", ndtAt(1.0, Eigen::Vector3d(110.1, 205.0, 10.0))));
  // t = 1.05: NDT diverged -> the INS state at 1.05, (110.5, 205.25, 10).
  ScanMatch diverged = ndtAt(1.05, Eigen::Vector3d(115.0, 205.0, 10.0));
  diverged.converged = false;
  diverged.reason = "diverged";
  feeder.send(ScanMatchEvent("ndt", diverged));
  // t = 1.08: NVTL 0.75 is below this pipeline's 0.8 -> the INS.
  ScanMatch low = ndtAt(1.08, Eigen::Vector3d(111.0, 205.4, 10.0));  // consistent but low NVTL
  low.nvtl = 0.75;
  feeder.send(ScanMatchEvent("ndt", low));
  // t = 2.0: no INS state within 0.05 s: nothing published, counted.
  feeder.send(ScanMatchEvent("ndt", ndtAt(2.0, Eigen::Vector3d(120.0, 210.0, 10.0))));

  ASSERT_EQ(sink.solutions.size(), 3u);
  EXPECT_EQ(sink.solutions[0].solution, "ndt_fde");
  EXPECT_DOUBLE_EQ(sink.solutions[0].state.t, 1.0);
  EXPECT_TRUE(sink.solutions[0].state.position_enu_m.isApprox(Eigen::Vector3d(110.1, 205.0, 10.0)));
  EXPECT_DOUBLE_EQ(sink.solutions[0].state.covariance(0, 0), 1e-4);
  EXPECT_TRUE(sink.solutions[0].has_attitude);
  EXPECT_DOUBLE_EQ(sink.solutions[1].state.t, 1.05);
  EXPECT_TRUE(
      sink.solutions[1].state.position_enu_m.isApprox(Eigen::Vector3d(110.5, 205.25, 10.0)));
  EXPECT_DOUBLE_EQ(sink.solutions[1].state.covariance(0, 0), 0.04);
  EXPECT_TRUE(sink.solutions[2].state.position_enu_m.isApprox(Eigen::Vector3d(110.8, 205.4, 10.0)));

  const HealthReport h = plugin->health();
  EXPECT_EQ(h.values.at("scans"), "4");
  EXPECT_EQ(h.values.at("chose_ins_gnss_lidar"), "1");
  EXPECT_EQ(h.values.at("chose_ins_gnss"), "2");
  EXPECT_EQ(h.values.at("scans_without_nav_state"), "1");
  EXPECT_EQ(h.values.at("reason.ndt_consistent"), "1");
  EXPECT_EQ(h.values.at("reason.ndt_unhealthy"), "2");
  EXPECT_EQ(h.values.at("integrity_alerts"), "2");  // INS: HPL 6 x 0.2 m = 1.2 m > 0.72 m
  EXPECT_EQ(h.level, HealthLevel::kWarn);           // a scan without a usable solution
  EXPECT_EQ(h.values.at("nav_states_out_of_order"), "0");
}

TEST(FdieArbitratorPlugin, CountsNavStatesThatRepeatOrGoBack) {
  const auto plugin =
      createPlugin("ins_ndt_fdie::FdieArbitrator", "libins_ndt_fdie_fdie_arbitrator.so");
  plugin->initialize(yaml::FromText("nav_state_source: ins\n"), PipelineContext{});
  Feeder feeder;
  plugin->observeBegin(feeder);
  feeder.send(NavStateEvent("ins", insAt(1.0)));
  feeder.send(NavStateEvent("ins", insAt(1.0)));  // repeated
  feeder.send(NavStateEvent("ins", insAt(0.5)));  // backwards
  feeder.send(NavStateEvent("ins", insAt(1.1)));
  EXPECT_EQ(plugin->health().values.at("nav_states_out_of_order"), "2");
}

TEST(FdieArbitratorPlugin, PublishesADecisionPerScanAndLogsEveryOneIncludingTheSkipped) {
  const auto plugin =
      createPlugin("ins_ndt_fdie::FdieArbitrator", "libins_ndt_fdie_fdie_arbitrator.so");
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "ins_ndt_fdie_test_fdie_decisions";
  std::filesystem::remove_all(dir);
  PipelineContext context;
  context.output_dir = dir.string();
  plugin->initialize(yaml::FromText("solution_name: ndt_fdie\n"), context);
  Feeder feeder;
  Sink sink;
  plugin->observeBegin(feeder);
  sink.observeBegin(*plugin);

  feeder.send(NavStateEvent("ins", insAt(0.9)));
  feeder.send(NavStateEvent("ins", insAt(1.1)));
  feeder.send(NavStateEvent("ins", insAt(1.0)));  // out of order: ignored, counted
  // Consistent, fed back; the FDI branches are carried into the decision.
  ScanMatch good = ndtAt(1.0, Eigen::Vector3d(110.1, 205.0, 10.0));
  good.fdi_height_branch = "prior";
  good.fdi_roll_branch = "kept";
  feeder.send(ScanMatchEvent("ndt", good));
  // NaN in the covariance: unhealthy, the INS/GNSS state, not fed back.
  ScanMatch nan = ndtAt(1.02, Eigen::Vector3d(110.2, 205.1, 10.0));
  nan.covariance(1, 1) = std::numeric_limits<double>::quiet_NaN();
  feeder.send(ScanMatchEvent("ndt", nan));
  // Not positive definite: the same.
  ScanMatch indefinite = ndtAt(1.04, Eigen::Vector3d(110.4, 205.2, 10.0));
  indefinite.covariance(0, 1) = indefinite.covariance(1, 0) = 1.0;
  feeder.send(ScanMatchEvent("ndt", indefinite));
  // No INS/GNSS state at the scan time: a decision of choice none, no solution.
  feeder.send(ScanMatchEvent("ndt", ndtAt(3.0, Eigen::Vector3d(130.0, 215.0, 10.0))));
  feeder.send(EndOfDataEvent(3.0));  // the decisions file is complete

  ASSERT_EQ(sink.decisions.size(), 4u);
  EXPECT_EQ(sink.decisions[0].choice, "ins_gnss_lidar");
  EXPECT_EQ(sink.decisions[0].reason, "ndt_consistent");
  EXPECT_EQ(sink.decisions[0].fdi_height_branch, "prior");
  EXPECT_TRUE(sink.decisions[0].fed_back);
  EXPECT_EQ(sink.decisions[1].choice, "ins_gnss");
  EXPECT_EQ(sink.decisions[1].ndt_health, "covariance_not_finite");
  EXPECT_FALSE(sink.decisions[1].fed_back);
  EXPECT_EQ(sink.decisions[2].ndt_health, "covariance_not_positive_definite");
  EXPECT_EQ(sink.decisions[3].choice, "none");
  EXPECT_EQ(sink.decisions[3].reason, "no_nav_state");
  EXPECT_EQ(sink.integrity.size(), 3u);  // one per decided scan
  EXPECT_EQ(sink.integrity[0].solution, "ins_gnss_lidar");
  EXPECT_EQ(sink.integrity[1].solution, "ins_gnss");
  ASSERT_EQ(sink.fed_back.size(), 1u);  // the accepted registration, unchanged
  EXPECT_DOUBLE_EQ(sink.fed_back[0].match.t, 1.0);
  EXPECT_TRUE(
      sink.fed_back[0].match.registration_covariance.isApprox(good.registration_covariance));
  EXPECT_EQ(sink.solutions.size(), 3u);

  const HealthReport h = plugin->health();
  EXPECT_EQ(h.values.at("nav_states_out_of_order"), "1");
  EXPECT_EQ(h.values.at("scans_without_nav_state"), "1");
  EXPECT_EQ(h.values.at("reason.ndt_unhealthy"), "2");

  std::ifstream csv(dir / "fdie_decisions_ndt_fdie.csv");
  ASSERT_TRUE(csv.good());
  std::vector<std::string> lines;
  for (std::string line; std::getline(csv, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 5u);  // header + every decision
  EXPECT_EQ(lines[0].rfind("time_s,choice,reason,ndt_health", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("1.0000,ins_gnss_lidar,ndt_consistent,\"ok\",1,", 0), 0u) << lines[1];
  EXPECT_NE(lines[1].find(",prior,kept,1,"), std::string::npos) << lines[1];
  EXPECT_EQ(lines[4].rfind("3.0000,none,no_nav_state,", 0), 0u) << lines[4];
}

}  // namespace
}  // namespace ins_ndt_fdie
