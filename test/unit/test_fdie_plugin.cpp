/** @brief The FdieArbitrator module: loaded by name, fed NavStates and ScanMatches, its output. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/plugin_loader.h>

#include <cmath>
#include <vector>

namespace ins_ndt_fdie {
namespace {

using mrpt::containers::yaml;

/** Publishes whatever the test hands it (the NDT matcher's and the INS filter's role). */
class Feeder : public mrpt::system::CObservable {
 public:
  void send(const mrpt::system::mrptEvent& e) const { publishEvent(e); }
};

/** Records the NavSolutions the plugin publishes. */
class Sink : public mrpt::system::CObserver {
 public:
  std::vector<NavSolution> solutions;

 protected:
  void OnEvent(const mrpt::system::mrptEvent& e) override {
    if (const auto* s = dynamic_cast<const NavSolutionEvent*>(&e)) solutions.push_back(s->solution);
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

}  // namespace
}  // namespace ins_ndt_fdie
