/** @brief The IntegrityMonitor module: loaded by name, fed solutions and FDE decisions, its CSV. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/gnss_lockout_event.h>
#include <ins_ndt_fdie/plugin_loader.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace ins_ndt_fdie {
namespace {

using mrpt::containers::yaml;

class Feeder : public mrpt::system::CObservable {
 public:
  void send(const mrpt::system::mrptEvent& e) const { publishEvent(e); }
};

class Sink : public mrpt::system::CObserver {
 public:
  std::vector<IntegrityStatus> integrity;

 protected:
  void OnEvent(const mrpt::system::mrptEvent& e) override {
    if (const auto* i = dynamic_cast<const IntegrityEvent*>(&e)) integrity.push_back(i->status);
  }
};

NavSolution solutionAt(const std::string& name, double t, double north_m, double sigma_m) {
  NavSolution s;
  s.solution = name;
  s.state.t = t;
  s.state.position_enu_m = Eigen::Vector3d(10.0 * t, north_m, 0.0);
  s.state.covariance = Eigen::Matrix<double, 9, 9>::Identity() * sigma_m * sigma_m;
  s.state.covariance(8, 8) = 1e-6;
  s.has_attitude = true;
  return s;
}

std::vector<std::string> lines(const std::filesystem::path& path) {
  std::ifstream file(path.string());
  std::vector<std::string> out;
  for (std::string line; std::getline(file, line);) out.push_back(line);
  return out;
}

struct Monitor {
  PluginBase::Ptr plugin;
  Feeder feeder;
  Sink sink;
  std::filesystem::path dir;
  explicit Monitor(
      const std::string& test,
      const std::string& params = "alert_limits: freeway\nconsistency_inflation: false\n") {
    plugin = createPlugin("ins_ndt_fdie::IntegrityMonitor", "libins_ndt_fdie_integrity_monitor.so");
    dir = std::filesystem::path(::testing::TempDir()) / ("integrity_monitor_" + test);
    std::filesystem::remove_all(dir);
    PipelineContext context;
    context.output_dir = dir.string();
    plugin->initialize(yaml::FromText(params), context);
    plugin->observeBegin(feeder);
    sink.observeBegin(*plugin);
  }
};

}  // namespace

TEST(IntegrityMonitorPlugin, OneRowAndOneEventPerPrimaryEpoch) {
  Monitor m("rows");
  for (int k = 0; k < 10; ++k) {
    const double t = 100.0 + 0.1 * k;
    m.feeder.send(NavSolutionEvent(solutionAt("ins_gnss_lidar", t, 0.0, 0.02)));
    if (k == 4) {
      FdieDecision d;
      d.t = t;
      d.reason = "mahalanobis_test_failed";
      m.feeder.send(FdieDecisionEvent(d));
    }
    // the sub-filter without LiDAR: 0.1 m north of it; at k = 7 a LiDAR fault pulls the
    // primary 2 m off (the primary is then 2 m south of the sub-filter)
    m.feeder.send(NavSolutionEvent(solutionAt("ins_gnss_fi", t, k == 7 ? 2.0 : 0.1, 0.05)));
    m.feeder.send(NavSolutionEvent(solutionAt("rts", t, 0.0, 0.01)));  // ignored
  }
  m.plugin->deliver(EndOfDataEvent(101.0));
  ASSERT_EQ(m.sink.integrity.size(), 10u);
  const std::vector<std::string> csv = lines(m.dir / "integrity_ins_gnss_lidar.csv");
  ASSERT_EQ(csv.size(), 11u);
  EXPECT_EQ(csv[0].rfind("time_s,lateral_pl_m,longitudinal_pl_m,horizontal_pl_m,vertical_pl_m,", 0),
            0u);
  EXPECT_EQ(csv[1].rfind("100.0000,", 0), 0u) << csv[1];
  for (size_t k = 0; k < m.sink.integrity.size(); ++k) {
    const IntegrityStatus& s = m.sink.integrity[k];
    EXPECT_NEAR(s.t, 100.0 + 0.1 * static_cast<double>(k), 1e-9);
    EXPECT_EQ(s.fault_detected, k == 7) << k;
    EXPECT_EQ(s.available, k != 7) << k << " " << s.reason;
    EXPECT_EQ(s.alert(), k == 7) << k;
    EXPECT_EQ(s.events, k == 4 ? "fde_excluded_ndt:mahalanobis_test_failed" : "") << k;
    EXPECT_GT(s.lateral_protection_level_m, 0.0);
    EXPECT_EQ(s.lateral_alert_limit_m, 0.57);
  }
  EXPECT_EQ(m.plugin->health().values.at("faults_detected"), "1");
}

TEST(IntegrityMonitorPlugin, ASubFilterThatNeverPublishesGivesUnavailableEpochs) {
  Monitor m("missing");
  for (int k = 0; k < 5; ++k)
    m.feeder.send(NavSolutionEvent(solutionAt("ins_gnss_lidar", 0.1 * k, 0.0, 0.02)));
  EXPECT_TRUE(m.sink.integrity.empty());  // waiting for the sub-filter
  m.plugin->deliver(EndOfDataEvent(1.0));
  ASSERT_EQ(m.sink.integrity.size(), 5u);
  for (const IntegrityStatus& s : m.sink.integrity) {
    EXPECT_FALSE(s.available);
    EXPECT_EQ(s.reason, "sub_filter_missing:ins_gnss_fi");
  }
  EXPECT_EQ(m.plugin->health().values.at("unavailable.sub_filter_missing:ins_gnss_fi"), "5");
}

TEST(IntegrityMonitorPlugin, APrimaryGnssLockOutIsAnEventAndAlertsUntilItEnds) {
  Monitor m("lockout");
  for (int k = 0; k < 10; ++k) {
    const double t = 100.0 + 0.1 * k;
    if (k == 3)
      m.feeder.send(GnssLockoutEvent("ins_gnss_lidar", t - 0.05, true, "gnss_horizontal"));
    if (k == 4) m.feeder.send(GnssLockoutEvent("ins_gnss_fi", t - 0.05, true, "gnss_vertical"));
    if (k == 7)
      m.feeder.send(GnssLockoutEvent("ins_gnss_lidar", t - 0.05, false, "gnss_horizontal"));
    m.feeder.send(NavSolutionEvent(solutionAt("ins_gnss_lidar", t, 0.0, 0.02)));
    m.feeder.send(NavSolutionEvent(solutionAt("ins_gnss_fi", t, 0.1, 0.05)));
  }
  m.plugin->deliver(EndOfDataEvent(101.0));
  ASSERT_EQ(m.sink.integrity.size(), 10u);
  for (size_t k = 0; k < m.sink.integrity.size(); ++k) {
    const IntegrityStatus& s = m.sink.integrity[k];
    const bool locked = k >= 3 && k < 7;  // the sub-filter's lock-out is an event only
    EXPECT_EQ(s.alert(), locked) << k;
    EXPECT_EQ(s.reason, locked ? "gnss_locked_out" : "ok") << k;
    EXPECT_GT(s.lateral_protection_level_m, 0.0) << k;
  }
  EXPECT_EQ(m.sink.integrity[3].events, "ins_gnss_lidar:gnss_lockout_start:gnss_horizontal");
  EXPECT_EQ(m.sink.integrity[4].events, "ins_gnss_fi:gnss_lockout_start:gnss_vertical");
  EXPECT_EQ(m.sink.integrity[7].events, "ins_gnss_lidar:gnss_lockout_end:gnss_horizontal");
  EXPECT_EQ(m.plugin->health().values.at("gnss_lockouts"), "2");
  EXPECT_EQ(m.plugin->health().values.at("gnss_locked_out_epochs"), "4");
}

TEST(IntegrityMonitorPlugin, UnknownParamsAreRejectedNamingTheKey) {
  const auto plugin =
      createPlugin("ins_ndt_fdie::IntegrityMonitor", "libins_ndt_fdie_integrity_monitor.so");
  try {
    plugin->initialize(yaml::FromText("alert_limit: freeway\n"), PipelineContext{});
    FAIL() << "unknown key accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("alert_limit"), std::string::npos) << e.what();
  }
  EXPECT_ANY_THROW(
      plugin->initialize(yaml::FromText("integrity_risk_per_epoch: 2\n"), PipelineContext{}));
}

}  // namespace ins_ndt_fdie
