/** @brief Tests of the simulator's injected GNSS faults: jumps, freezes, outages, bad input. */
#include <sim_source.h>
#include "test_paths.h"

#include <ins_ndt_fdie/geodesy.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace ins_ndt_fdie;
using namespace ins_ndt_fdie::sim;

namespace {

std::string scenarioPath(const std::string& name) {
  return test::sourceDir() + "/launch_cfg/scenarios/" + name + ".yaml";
}

/** Only the GNSS streams (no LiDAR ray casting). */
SimSourceOptions gnssOnly() {
  SimSourceOptions o;
  o.imu_topic = o.lidar_topic = "";
  o.emit_no_fix = true;
  return o;
}

/** The smoke scenario with `faults_yaml` as its gnss.faults list. */
std::unique_ptr<SimSource> smokeSource(const std::string& faults_yaml) {
  Scenario scenario = loadScenario(scenarioPath("smoke"));
  if (!faults_yaml.empty())
    scenario.gnss_section = mrpt::containers::yaml::FromText("faults:\n" + faults_yaml);
  return std::make_unique<SimSource>(Simulation(scenario), gnssOnly());
}

/** Every GNSS epoch of a source, in time order. */
std::vector<SimGnssEpoch> allEpochs(SimSource& source) {
  std::vector<SimGnssEpoch> epochs;
  const double rate_hz = source.gnssParams().rate_hz;
  const size_t count = static_cast<size_t>(std::floor(source.simulation().duration() * rate_hz));
  for (size_t k = 0; k <= count; ++k)
    epochs.push_back(source.gnssEpochAt(static_cast<double>(k) / rate_hz));
  return epochs;
}

Datum smokeDatum(const SimSource& source) {
  const ScenarioHeader& h = source.simulation().scenario().header;
  return Datum::fromOrigin({h.origin_latitude_deg, h.origin_longitude_deg, h.origin_height_m});
}

bool inWindow(const SimGnssEpoch& e, const SimSource& s, double start_s, double duration_s) {
  const double t = e.t - s.simulation().scenario().header.start_time_s;
  return t >= start_s - 1e-9 && t < start_s + duration_s - 1e-9;
}

constexpr double kStart_s = 8.0, kDuration_s = 2.0;  // on the smoke's intersection leg

}  // namespace

class GnssJump : public ::testing::TestWithParam<double> {};

TEST_P(GnssJump, MovesTheFixesByExactlyTheVectorForExactlyTheWindow) {
  const Eigen::Vector3d jump =
      GetParam() * Eigen::Vector3d(0.6, -0.8, 0.0) + Eigen::Vector3d(0.0, 0.0, 0.25 * GetParam());
  std::ostringstream faults;
  faults << "  - {type: jump, start_s: " << kStart_s << ", duration_s: " << kDuration_s
         << ", east_m: " << jump.x() << ", north_m: " << jump.y() << ", up_m: " << jump.z()
         << "}\n";
  auto base = smokeSource(""), faulty = smokeSource(faults.str());
  const std::vector<SimGnssEpoch> a = allEpochs(*base), b = allEpochs(*faulty);
  ASSERT_EQ(a.size(), b.size());
  const Datum datum = smokeDatum(*base);
  size_t jumped = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].has_fix, b[k].has_fix) << "epoch " << k;
    if (!a[k].has_fix) continue;
    const Eigen::Vector3d moved =
        datum.toEnu({b[k].fix.latitude_deg, b[k].fix.longitude_deg, b[k].fix.height_m}) -
        datum.toEnu({a[k].fix.latitude_deg, a[k].fix.longitude_deg, a[k].fix.height_m});
    const bool inside = inWindow(a[k], *base, kStart_s, kDuration_s);
    EXPECT_LT((moved - (inside ? jump : Eigen::Vector3d::Zero())).norm(), 1e-6) << "epoch " << k;
    EXPECT_LT(
        (b[k].error_enu_m - a[k].error_enu_m - (inside ? jump : Eigen::Vector3d::Zero())).norm(),
        1e-9);
    EXPECT_EQ(b[k].fault, inside ? "jump" : "");
    EXPECT_EQ(b[k].velocity.velocity_enu_mps, a[k].velocity.velocity_enu_mps);
    jumped += inside;
  }
  EXPECT_EQ(jumped, static_cast<size_t>(kDuration_s * base->gnssParams().rate_hz));
  EXPECT_EQ(faulty->gnssCounts().faulted, jumped);
}

INSTANTIATE_TEST_SUITE_P(Magnitudes_m, GnssJump, ::testing::Values(5.0, 10.0, 20.0, 40.0));

TEST(GnssFaults, OutageGivesNoFixesInsideAndChangesNothingOutside) {
  std::ostringstream faults;
  faults << "  - {type: outage, start_s: " << kStart_s << ", duration_s: " << kDuration_s << "}\n";
  auto base = smokeSource(""), faulty = smokeSource(faults.str());
  const std::vector<SimGnssEpoch> a = allEpochs(*base), b = allEpochs(*faulty);
  ASSERT_EQ(a.size(), b.size());
  size_t silenced = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    if (inWindow(a[k], *base, kStart_s, kDuration_s)) {
      EXPECT_FALSE(b[k].has_fix) << "epoch " << k;
      EXPECT_EQ(b[k].fix.status, GnssFixStatus::kNoFix);
      silenced += a[k].has_fix;
      continue;
    }
    ASSERT_EQ(a[k].has_fix, b[k].has_fix);
    EXPECT_EQ(a[k].fix.latitude_deg, b[k].fix.latitude_deg);
    EXPECT_EQ(a[k].fix.height_m, b[k].fix.height_m);
  }
  EXPECT_GT(silenced, 10u);
  EXPECT_EQ(faulty->gnssCounts().outages, base->gnssCounts().outages + silenced);
}

TEST(GnssFaults, FreezeRepeatsTheLastFixWithNewStamps) {
  std::ostringstream faults;
  faults << "  - {type: freeze, start_s: " << kStart_s << ", duration_s: " << kDuration_s << "}\n";
  auto base = smokeSource(""), faulty = smokeSource(faults.str());
  const std::vector<SimGnssEpoch> a = allEpochs(*base), b = allEpochs(*faulty);
  ASSERT_EQ(a.size(), b.size());
  const SimGnssEpoch* last_before = nullptr;
  size_t frozen = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    if (!inWindow(a[k], *base, kStart_s, kDuration_s)) {
      if (b[k].t < base->utc(kStart_s) && b[k].has_fix) last_before = &b[k];
      EXPECT_EQ(a[k].fix.latitude_deg, b[k].fix.latitude_deg);
      continue;
    }
    ASSERT_NE(last_before, nullptr);
    ASSERT_TRUE(b[k].has_fix);
    EXPECT_EQ(b[k].fix.latitude_deg, last_before->fix.latitude_deg);
    EXPECT_EQ(b[k].fix.longitude_deg, last_before->fix.longitude_deg);
    EXPECT_EQ(b[k].fix.height_m, last_before->fix.height_m);
    EXPECT_EQ(b[k].velocity.velocity_enu_mps, last_before->velocity.velocity_enu_mps);
    EXPECT_DOUBLE_EQ(b[k].fix.t, a[k].t);
    // The error grows with the distance driven since the freeze (the car moves, the fix not).
    const Eigen::Vector3d frozen_at = last_before->true_antenna_enu_m + last_before->error_enu_m;
    EXPECT_LT((b[k].error_enu_m - (frozen_at - b[k].true_antenna_enu_m)).norm(), 1e-9);
    ++frozen;
  }
  EXPECT_EQ(frozen, static_cast<size_t>(kDuration_s * base->gnssParams().rate_hz));
}

TEST(GnssFaults, NoFaultsChangeNothing) {
  auto base = smokeSource(""), empty = smokeSource("  []\n");
  const std::vector<SimGnssEpoch> a = allEpochs(*base), b = allEpochs(*empty);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].fix.latitude_deg, b[k].fix.latitude_deg);
    EXPECT_EQ(a[k].fix.height_m, b[k].fix.height_m);
    EXPECT_EQ(a[k].velocity.velocity_enu_mps, b[k].velocity.velocity_enu_mps);
    EXPECT_EQ(b[k].fault, "");
  }
  EXPECT_EQ(empty->gnssCounts().faulted, 0u);
}

struct BadFault {
  std::string yaml;
  std::string key;  ///< the error message must name it
};

class GnssFaultsBadInput : public ::testing::TestWithParam<BadFault> {};

TEST_P(GnssFaultsBadInput, IsAConfigErrorNamingTheKey) {
  const mrpt::containers::yaml section =
      mrpt::containers::yaml::FromText("faults:\n" + GetParam().yaml);
  try {
    loadGnssSimParams(section, "test: gnss");
    FAIL() << "accepted: " << GetParam().yaml;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().key), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("faults["), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, GnssFaultsBadInput,
    ::testing::Values(
        BadFault{"  - {type: jump, start_s: 5, duration_s: -1, east_m: 5}\n", "duration_s"},
        BadFault{"  - {type: jump, start_s: 5, duration_s: 0, east_m: 5}\n", "duration_s"},
        BadFault{"  - {type: spoof, start_s: 5, duration_s: 1}\n", "type"},
        BadFault{"  - {type: jump, start_s: -2, duration_s: 1}\n", "start_s"},
        BadFault{"  - {type: outage, start_s: 5, duration_s: 1, magnitude: 3}\n", "magnitude"},
        BadFault{"  - {type: outage, start_s: 5, duration_s: 1, east_m: 3}\n", "east_m"},
        BadFault{"  - {type: jump, start_s: 5, duration_s: 5, east_m: 5}\n"
                 "  - {type: outage, start_s: 9, duration_s: 5}\n",
                 "overlaps"},
        BadFault{"  - {type: freeze, start_s: 20, duration_s: 5}\n"
                 "  - {type: jump, start_s: 10, duration_s: 10.5, north_m: 5}\n",
                 "start_s"}));

TEST(GnssFaults, FaultsCsvListsTheWindowsInUtc) {
  const std::vector<GnssFaultParams> faults = parseGnssFaults(
      mrpt::containers::yaml::FromText("- {type: jump, start_s: 5, duration_s: 5, east_m: 10}\n"
                                       "- {type: outage, start_s: 1, duration_s: 2}\n"),
      "test");
  ASSERT_EQ(faults.size(), 2u);
  EXPECT_EQ(faults[0].type, "outage");  // sorted by start
  const std::string path = ::testing::TempDir() + "/faults.csv";
  writeGnssFaultsCsv(path, faults, 1000.0);
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_EQ(text.str(),
            "start_s,end_s,type,east_m,north_m,up_m\n"
            "1001.000,1003.000,outage,0.000,0.000,0.000\n"
            "1005.000,1010.000,jump,10.000,0.000,0.000\n");
}

TEST(GnssFaults, StressScenarioPutsJumpsInOpenSkyAndTheOutageInTheCanyon) {
  const Scenario scenario = loadScenario(scenarioPath("urban_loop_gnss_faults"));
  const GnssSimParams gnss = loadGnssSimParams(scenario.gnss_section, "gnss");
  const std::vector<Segment> segments = Route(scenario, GroundModel(scenario.world)).segments();
  const auto labelAt = [&](double t) {
    for (const Segment& s : segments)
      if (t >= s.t_start_s && t < s.t_end_s) return s.label;
    return std::string("none");
  };
  std::vector<double> jumps_m;
  double outage_s = 0.0;
  for (const GnssFaultParams& f : gnss.faults) {
    const double end_s = f.start_s + f.duration_s - 1e-6;
    if (f.type == "jump") {
      EXPECT_EQ(labelAt(f.start_s), "open_sky") << "jump at " << f.start_s;
      EXPECT_EQ(labelAt(end_s), "open_sky") << "jump at " << f.start_s;
      // 10 s after it in open sky for GNSS (open_sky, or feature_poor's open fields)
      const std::string after = labelAt(end_s + 10.0);
      EXPECT_TRUE(after == "open_sky" || after == "feature_poor") << after;
      jumps_m.push_back(std::hypot(f.east_m, f.north_m, f.up_m));
    }
    if (f.type == "outage") {
      EXPECT_EQ(labelAt(f.start_s), "canyon");
      EXPECT_EQ(labelAt(end_s - 10.0), "canyon");  // covers the canyon-tunnel-canyon stretch
      outage_s += f.duration_s;
    }
  }
  ASSERT_EQ(jumps_m.size(), 4u);
  for (size_t i = 0; i < jumps_m.size(); ++i)
    EXPECT_NEAR(jumps_m[i], 5.0 * std::pow(2.0, static_cast<double>(i)), 1e-12);
  EXPECT_EQ(outage_s, 60.0);
}
