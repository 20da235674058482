/** @brief Tests of the simulator as a live source: streams, seeds, the GNSS sky model and error
 * series. */
#include "sim_outputs_test_support.h"

#include <gtest/gtest.h>

using namespace ins_ndt_fdie;
using namespace ins_ndt_fdie::sim;
using namespace ins_ndt_fdie::sim_test;
namespace fs = std::filesystem;

TEST(SimSource, MessagesInStampOrderAtTheConfiguredRates) {
  auto source = SimSource::fromFile(scenarioPath("smoke"));
  const double duration_s = source->simulation().duration();
  std::map<std::string, size_t> count;
  Time last = -1.0;
  size_t out_of_order = 0;
  while (auto msg = source->next()) {
    const Time t = stampOf(msg->payload);
    if (t < last) ++out_of_order;
    last = t;
    ++count[msg->stream];
  }
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_LE(duration_s, 30.0);
  const auto [begin, end] = source->timeSpan();
  EXPECT_DOUBLE_EQ(begin, source->simulation().scenario().header.start_time_s);
  EXPECT_NEAR(end - begin, duration_s, 1e-6);  // UTC ~1.6e9 s: ulp 2.4e-7
  EXPECT_EQ(count["/imu/data"], static_cast<size_t>(std::floor(duration_s * 100.0 + 1e-9)) + 1);
  const size_t gnss_epochs = static_cast<size_t>(std::floor(duration_s * 10.0 + 1e-9)) + 1;
  EXPECT_EQ(source->gnssCounts().epochs, gnss_epochs);
  EXPECT_EQ(count["/gnss/fix"], source->gnssCounts().fixes);
  EXPECT_EQ(count["/gnss/vel"], source->gnssCounts().fixes);
  EXPECT_EQ(source->stats().skipped("/gnss/fix", "no_fix_status"), source->gnssCounts().outages);
  EXPECT_EQ(count["/velodyne_points"], source->simulation().sweepCount());
  EXPECT_GT(source->pointsEmitted(), 1000u * count["/velodyne_points"]);
}

TEST(SimSource, SameSeedGivesIdenticalMessages) {
  SimSourceOptions options;  // every stream, the first 3 s
  auto a = SimSource::fromFile(scenarioPath("smoke"), options);
  auto b = SimSource::fromFile(scenarioPath("smoke"), options);
  const Time stop = a->timeSpan().first + 3.0;
  size_t compared = 0;
  while (true) {
    auto ma = a->next();
    auto mb = b->next();
    ASSERT_EQ(ma.has_value(), mb.has_value());
    if (!ma || stampOf(ma->payload) > stop) break;
    ASSERT_EQ(ma->stream, mb->stream);
    ASSERT_EQ(stampOf(ma->payload), stampOf(mb->payload));
    if (const auto* imu = std::get_if<ImuSample>(&ma->payload)) {
      const auto& other = std::get<ImuSample>(mb->payload);
      ASSERT_EQ(imu->specific_force_mps2, other.specific_force_mps2);
      ASSERT_EQ(imu->angular_rate_radps, other.angular_rate_radps);
    } else if (const auto* fix = std::get_if<GnssFix>(&ma->payload)) {
      const auto& other = std::get<GnssFix>(mb->payload);
      ASSERT_EQ(fix->latitude_deg, other.latitude_deg);
      ASSERT_EQ(fix->longitude_deg, other.longitude_deg);
      ASSERT_EQ(fix->height_m, other.height_m);
    } else if (const auto* scan = std::get_if<std::shared_ptr<const LidarScan>>(&ma->payload)) {
      const auto& other = std::get<std::shared_ptr<const LidarScan>>(mb->payload);
      ASSERT_EQ((*scan)->points.size(), other->points.size());
      for (size_t i = 0; i < other->points.size(); ++i) {
        ASSERT_EQ((*scan)->points[i].x, other->points[i].x);
        ASSERT_EQ((*scan)->points[i].time_offset_s, other->points[i].time_offset_s);
      }
    }
    ++compared;
  }
  EXPECT_GT(compared, 300u);
}

TEST(SimSource, ImuSectionIsStrict) {
  Scenario scenario = loadScenario(scenarioPath("smoke"));
  scenario.imu_section = mrpt::containers::yaml::FromText("rate_hz: 100\nrate: 5\n");
  try {
    SimSource source{Simulation(scenario)};
    FAIL() << "unknown key accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rate"), std::string::npos) << e.what();
  }
  scenario.imu_section = mrpt::containers::yaml::Map();
  scenario.gnss_section = mrpt::containers::yaml::FromText("rate_hz: -1\n");
  EXPECT_THROW(SimSource{Simulation(scenario)}, ConfigError);
}

/** The first `count` IMU samples of the smoke drive with the given `imu` section. */
std::vector<ImuSample> smokeImu(const std::string& imu_yaml, size_t count) {
  Scenario scenario = loadScenario(scenarioPath("smoke"));
  scenario.imu_section = mrpt::containers::yaml::FromText(imu_yaml);
  SimSourceOptions imu_only;
  imu_only.gnss_fix_topic = imu_only.gnss_velocity_topic = imu_only.lidar_topic = "";
  SimSource source{Simulation(scenario), imu_only};
  std::vector<ImuSample> samples;
  while (samples.size() < count) {
    const std::optional<SensorMessage> message = source.next();
    if (!message) break;
    if (const auto* imu = std::get_if<ImuSample>(&message->payload)) samples.push_back(*imu);
  }
  return samples;
}

TEST(SimSource, CustomImuErrorsAreTheScenariosOwn) {
  // Only white noise, 0.6 m/s/sqrt(h) = 0.01 m/s²/sqrt(Hz): 0.1 m/s² per axis at 100 Hz.
  const std::string switches =
      "bias_instability: false\nturn_on_bias: false\nscale_factor: false\n";
  const std::vector<ImuSample> noisy =
      smokeImu("grade: custom\nerrors: {accel_random_walk_mps_per_sqrt_h: 0.6}\n" + switches, 1000);
  const std::vector<ImuSample> exact = smokeImu("white_noise: false\n" + switches, 1000);
  ASSERT_EQ(noisy.size(), 1000u);
  ASSERT_EQ(exact.size(), 1000u);
  double sum_sq = 0.0;
  for (size_t k = 0; k < noisy.size(); ++k) {
    ASSERT_EQ(noisy[k].t, exact[k].t);
    sum_sq += (noisy[k].specific_force_mps2 - exact[k].specific_force_mps2).squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(sum_sq / (3.0 * noisy.size())), 0.1, 0.006);
}

TEST(SimSource, ImuErrorsNeedTheCustomGrade) {
  Scenario scenario = loadScenario(scenarioPath("smoke"));
  scenario.imu_section =
      mrpt::containers::yaml::FromText("grade: tactical\nerrors: {gyro_scale_factor_ppm: 10}\n");
  try {
    SimSource source{Simulation(scenario)};
    FAIL() << "errors accepted with a preset grade";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("imu.errors"), std::string::npos) << e.what();
  }
  scenario.imu_section =
      mrpt::containers::yaml::FromText("grade: custom\nerrors: {gyro_scale_factor_ppm: -1}\n");
  EXPECT_THROW(SimSource{Simulation(scenario)}, ConfigError);
}

TEST(GnssSkyModel, SkyIsDeterministicAndAboveTheMask) {
  const auto a = makeSky(20, 10.0, 5), b = makeSky(20, 10.0, 5), c = makeSky(20, 10.0, 6);
  ASSERT_EQ(a.size(), 20u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].azimuth_deg, b[i].azimuth_deg);
    EXPECT_GE(a[i].elevation_deg, 10.0);
    EXPECT_LE(a[i].elevation_deg, 90.0);
    EXPECT_NEAR(a[i].unitEnu().norm(), 1.0, 1e-12);
  }
  EXPECT_NE(a[0].azimuth_deg, c[0].azimuth_deg);
}

TEST(GnssSkyModel, FewerSatellitesGiveLargerDop) {
  std::vector<Eigen::Vector3d> all, east_half_removed;
  for (const auto& s : makeSky(20, 10.0, 3)) {
    all.push_back(s.unitEnu());
    if (s.azimuth_deg > 180.0) east_half_removed.push_back(s.unitEnu());
  }
  double hdop_all, vdop_all, hdop_half, vdop_half, h, v;
  ASSERT_TRUE(dilutionOfPrecision(all, hdop_all, vdop_all));
  ASSERT_TRUE(dilutionOfPrecision(east_half_removed, hdop_half, vdop_half));
  EXPECT_LT(hdop_all, 1.5);
  EXPECT_GT(hdop_half, 1.5 * hdop_all);
  EXPECT_FALSE(dilutionOfPrecision({all[0], all[1], all[2]}, h, v));
}

TEST(GnssSkyModel, WallsBlockReflectAndBiasAwayFromTheReflectedSatellite) {
  World w = wallsWorld();
  w.add(makeBox({10.0, 0.0, 7.5}, {1.0, 200.0, 15.0}, 0.0, 0.5f, Category::kBuilding), "east");
  w.add(makeBox({-15.5, 0.0, 10.0}, {1.0, 200.0, 20.0}, 0.0, 0.5f, Category::kBuilding), "west");
  const RayCaster caster(w);
  GnssSimParams params;
  const std::vector<SatelliteDirection> sky = {
      satellite(0, 60),   satellite(180, 60), satellite(0, 20),
      satellite(180, 20), satellite(270, 70),  // visible over the west wall
      satellite(90, 30),                       // behind the east wall, reflected by the west facade
      satellite(90, 10)};                      // behind the east wall, its reflection blocked too
  const SkyObservation o = observeSky(caster, {0.0, 0.0, 2.0}, sky, params);
  EXPECT_EQ(o.visible, 5);
  EXPECT_EQ(o.nlos, 1);
  EXPECT_EQ(o.blocked, 1);
  ASSERT_TRUE(o.has_fix);
  // The reflected pseudorange is 2 d cos^2(30 deg) = 1.5 * 15 / cos(30 deg) = 26 m too long:
  // the solution moves away from the satellite (west).
  EXPECT_LT(o.nlos_bias_enu_m.x(), -1.0);
  EXPECT_LT(o.nlos_bias_enu_m.norm(), 26.0 * 10.0);
  EXPECT_NEAR(limitNlosBias({100.0, 0.0, 0.0}, params).norm(), params.nlos_max_jump_m, 1e-9);
}

TEST(GnssSkyModel, NoSkyUnderACeilingMeansNoFix) {
  World w = wallsWorld();
  w.add(makeBox({0.0, 0.0, 6.0}, {60.0, 60.0, 2.0}, 0.0, 0.5f, Category::kTunnel), "ceiling");
  const RayCaster caster(w);
  const SkyObservation o =
      observeSky(caster, {0.0, 0.0, 2.0}, makeSky(20, 10.0, 1), GnssSimParams{});
  EXPECT_EQ(o.visible, 0);
  EXPECT_EQ(o.nlos, 0);
  EXPECT_FALSE(o.has_fix);
}

TEST(GnssSkyModel, GnssSectionIsStrict) {
  EXPECT_THROW(loadGnssSimParams(mrpt::containers::yaml::FromText("sigma: 1\n"), "t"), ConfigError);
  EXPECT_THROW(
      loadGnssSimParams(
          mrpt::containers::yaml::FromText("nlos_min_jump_m: 50\nnlos_max_jump_m: 40\n"), "t"),
      ConfigError);
  EXPECT_EQ(loadGnssSimParams(mrpt::containers::yaml::Map(), "t").rate_hz, 10.0);
}

TEST(GnssErrorSeries, InterpolatesWrapsAndKeepsTheRecordedGaps) {
  const fs::path csv = scratchDir("error_series") / "errors.csv";
  {
    std::ofstream out(csv);
    out << "time_s,east_m,north_m,up_m,horizontal_m\n";
    for (int k : {0, 1, 2, 3, 8, 9, 10})  // no fix between 3 and 8 s
      out << 1000 + k << "," << k << "," << -2.0 * k << ",0.5," << k << "\n";
  }
  const GnssErrorSeries series = GnssErrorSeries::fromCsv(csv.string());
  EXPECT_EQ(series.size(), 7u);
  EXPECT_DOUBLE_EQ(series.duration(), 10.0);
  ASSERT_TRUE(series.at(1.25).has_value());
  EXPECT_NEAR((*series.at(1.25) - Eigen::Vector3d(1.25, -2.5, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(series.at(5.0).has_value());  // the receiver's outage is replayed
  ASSERT_TRUE(series.at(11.5).has_value());  // wraps after 10 s: 1.5 s
  EXPECT_NEAR(series.at(11.5)->x(), 1.5, 1e-12);
  {
    std::ofstream bad(csv);
    bad << "time_s,east_m,north_m,up_m\n1,0,0,0\n2,0,x,0\n";
  }
  try {
    GnssErrorSeries::fromCsv(csv.string());
    FAIL() << "a bad row must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("errors.csv:3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(GnssErrorSeries::fromCsv((csv.parent_path() / "missing.csv").string()),
               std::runtime_error);
}

TEST(GnssErrorSeries, ReplacesTheSkyModelOnTheChosenSegmentsOnly) {
  const fs::path csv = scratchDir("error_series_replay") / "errors.csv";
  {
    std::ofstream out(csv);
    out << "time_s,east_m,north_m,up_m\n";
    for (int k = 0; k <= 60; ++k)
      if (k < 3 || k > 4) out << k << "," << 10.0 + k << ",-3,2\n";  // no fix in (2, 5) s
  }
  Scenario scenario = loadScenario(scenarioPath("smoke"));
  scenario.gnss_section = mrpt::containers::yaml::FromText(
      "replay_error_series_csv: " + csv.string() + "\nreplay_on_segment: canyon\n");
  SimSource source(Simulation(scenario), gnssOnly());
  const auto segments = source.simulation().segments();
  size_t replayed = 0, replayed_outages = 0, modelled = 0;
  for (size_t k = 0; k < 120; ++k) {
    const double t = 0.1 * k;
    const SimGnssEpoch epoch = source.gnssEpochAt(t);
    const bool in_canyon = t >= segments.front().t_start_s && t < segments.front().t_end_s;
    ASSERT_EQ(segments.front().label, "canyon");
    EXPECT_EQ(epoch.replayed, in_canyon) << t;
    if (!in_canyon) {
      modelled += epoch.has_fix && std::abs(epoch.error_enu_m.z() - 2.0) > 1e-9;
      continue;
    }
    ++replayed;
    if (t > 2.0 && t < 5.0) {
      EXPECT_FALSE(epoch.has_fix) << t;
      replayed_outages += !epoch.has_fix;
    } else if (epoch.has_fix) {
      EXPECT_NEAR((epoch.error_enu_m - Eigen::Vector3d(10.0 + t, -3.0, 2.0)).norm(), 0.0, 1e-9)
          << t;
      EXPECT_TRUE(epoch.nlos) << t;  // >= 10 m horizontal: an NLOS-sized error
    }
  }
  EXPECT_GT(replayed, 50u);
  EXPECT_GT(replayed_outages, 20u);
  EXPECT_GT(modelled, 10u);
  EXPECT_EQ(source.gnssCounts().replayed, replayed);
  // The shipped scenario with the UrbanNav series loads (its path is relative to the file).
  auto shipped = SimSource::fromFile(scenarioPath("canyon_urbannav"), gnssOnly());
  size_t shipped_replayed = 0;
  for (size_t k = 0; k < 50; ++k) shipped_replayed += shipped->gnssEpochAt(1.0 * k).replayed;
  EXPECT_EQ(shipped_replayed, 50u);
  scenario.gnss_section = mrpt::containers::yaml::FromText("replay_error_series_csv: none.csv\n");
  try {
    SimSource missing{Simulation(scenario), gnssOnly()};
    FAIL() << "a missing series must throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("replay_error_series_csv"), std::string::npos);
  }
}

/** Per segment label: epochs, outages, NLOS epochs, horizontal error RMS of fixes. */
struct SegmentGnssStats {
  size_t epochs = 0, outages = 0, nlos = 0, fixes = 0, overconfident_nlos = 0;
  double sum_sq_horizontal_m2 = 0.0, sum_sq_clean_m2 = 0.0;  ///< all fixes; non-NLOS fixes
  double rms() const { return fixes ? std::sqrt(sum_sq_horizontal_m2 / fixes) : 0.0; }
  double cleanRms() const {
    return fixes > nlos ? std::sqrt(sum_sq_clean_m2 / (fixes - nlos)) : 0.0;
  }
};

std::map<std::string, SegmentGnssStats> gnssStatsBySegment(const std::string& scenario) {
  auto source = SimSource::fromFile(scenarioPath(scenario), gnssOnly());
  const auto segments = source->simulation().segments();
  std::map<std::string, SegmentGnssStats> stats;
  while (auto msg = source->next()) {
    if (!std::holds_alternative<GnssFix>(msg->payload)) continue;
    const SimGnssEpoch& e = source->lastGnssEpoch();
    const double t = e.t - source->utc(0.0);
    std::string label = "none";
    for (const auto& s : segments)
      if (t >= s.t_start_s && t <= s.t_end_s) label = s.label;
    SegmentGnssStats& st = stats[label];
    ++st.epochs;
    if (!e.has_fix) {
      ++st.outages;
      continue;
    }
    ++st.fixes;
    st.sum_sq_horizontal_m2 += e.error_enu_m.head<2>().squaredNorm();
    if (!e.nlos) st.sum_sq_clean_m2 += e.error_enu_m.head<2>().squaredNorm();
    if (e.nlos) {
      ++st.nlos;
      const double reported_sigma_m = std::sqrt(e.fix.covariance_enu_m2.trace());
      if (e.error_enu_m.norm() > 3.0 * reported_sigma_m) ++st.overconfident_nlos;
    }
  }
  return stats;
}

TEST(GnssSkyModel, ErrorStatisticsPerSegmentFollowTheEnvironment) {
  const auto height = gnssStatsBySegment("tunnel_height");  // open_sky then a tunnel
  const auto canyon = gnssStatsBySegment("canyon");
  ASSERT_TRUE(height.count("open_sky") && height.count("tunnel") && canyon.count("canyon"));
  const SegmentGnssStats& open = height.at("open_sky");
  const SegmentGnssStats& tunnel = height.at("tunnel");
  const SegmentGnssStats& deep = canyon.at("canyon");
  std::cout << "open sky: " << open.fixes << " fixes, rms " << open.rms() << " m (line of sight "
            << open.cleanRms() << " m), " << open.nlos << " NLOS, " << open.outages
            << " outages\ncanyon: " << deep.fixes << " fixes, rms " << deep.rms() << " m, "
            << deep.nlos << " NLOS, " << deep.outages << " outages\ntunnel: " << tunnel.epochs
            << " epochs, " << tunnel.outages << " outages\n";
  // Open sky: line-of-sight epochs carry the DGNSS noise (white 0.3 m + multipath 0.2 m per
  // axis -> ~0.5 m 2D RMS); low buildings still reflect some horizon satellites.
  EXPECT_LT(open.cleanRms(), 1.0);
  EXPECT_GT(open.cleanRms(), 0.2);
  EXPECT_LT(open.nlos, open.epochs / 4);
  EXPECT_EQ(open.outages, 0u);
  // Canyon: much larger errors, mostly NLOS jumps with overconfident covariance, outages.
  EXPECT_GT(deep.rms(), 5.0 * open.rms());
  EXPECT_GT(deep.nlos, deep.fixes / 2);
  EXPECT_GT(deep.outages, deep.epochs / 10);
  EXPECT_GT(deep.overconfident_nlos, deep.nlos * 3 / 4);
  // Tunnel leg (its open approaches included): no sky under the roof, no fix there.
  EXPECT_GT(tunnel.outages, tunnel.epochs * 4 / 10);
}
