/** @brief Tests of the simulator's outputs: live source, GNSS sky model, bag writer, sim command. */
#include <bag_writer.h>
#include <sim_source.h>
#include "test_paths.h"

#include <ins_ndt_fdie/bag_source.h>
#include <ins_ndt_fdie/geodesy.h>
#include <ins_ndt_fdie/trajectory.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

using namespace ins_ndt_fdie;
using namespace ins_ndt_fdie::sim;
namespace fs = std::filesystem;

namespace {

std::string scenarioPath(const std::string& name) {
  return test::sourceDir() + "/launch_cfg/scenarios/" + name + ".yaml";
}

fs::path scratchDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("ins_ndt_fdie_sim_outputs_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/** Only the GNSS streams (fast: no LiDAR ray casting). */
SimSourceOptions gnssOnly() {
  SimSourceOptions o;
  o.imu_topic = o.lidar_topic = "";
  o.emit_no_fix = true;
  return o;
}

/** Runs the program; returns its exit code. */
int runProgram(const std::string& arguments, const fs::path& log) {
  const std::string command = test::programPath() + " " + arguments + " > " + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/** `sim --scenario smoke.yaml` once for all SimCommand tests. */
const fs::path& smokeOutputs() {
  static const fs::path dir = [] {
    const fs::path d = scratchDir("smoke_sim");
    const int code = runProgram("sim --scenario " + scenarioPath("smoke") + " --out " + d.string(),
                                d / "sim.log");
    EXPECT_EQ(code, 0) << std::ifstream((d / "sim.log").string()).rdbuf();
    return d;
  }();
  return dir;
}

World wallsWorld() {
  World w;
  w.include({-100, -100});
  w.include({100, 100});
  return w;
}

SatelliteDirection satellite(double azimuth_deg, double elevation_deg) {
  SatelliteDirection s;
  s.azimuth_deg = azimuth_deg;
  s.elevation_deg = elevation_deg;
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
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

// ---------------------------------------------------------------------------------------------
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
      satellite(0, 60), satellite(180, 60), satellite(0, 20), satellite(180, 20),
      satellite(270, 70),  // visible over the west wall
      satellite(90, 30),   // behind the east wall, reflected by the west facade
      satellite(90, 10)};  // behind the east wall, its reflection blocked too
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
  const SkyObservation o = observeSky(caster, {0.0, 0.0, 2.0}, makeSky(20, 10.0, 1), GnssSimParams{});
  EXPECT_EQ(o.visible, 0);
  EXPECT_EQ(o.nlos, 0);
  EXPECT_FALSE(o.has_fix);
}

TEST(GnssSkyModel, GnssSectionIsStrict) {
  EXPECT_THROW(loadGnssSimParams(mrpt::containers::yaml::FromText("sigma: 1\n"), "t"), ConfigError);
  EXPECT_THROW(loadGnssSimParams(mrpt::containers::yaml::FromText(
                                     "nlos_min_jump_m: 50\nnlos_max_jump_m: 40\n"), "t"),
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
  ASSERT_TRUE(series.at(11.5).has_value());   // wraps after 10 s: 1.5 s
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
            << open.cleanRms() << " m), " << open.nlos
            << " NLOS, " << open.outages << " outages\ncanyon: " << deep.fixes << " fixes, rms "
            << deep.rms() << " m, " << deep.nlos << " NLOS, " << deep.outages
            << " outages\ntunnel: " << tunnel.epochs << " epochs, " << tunnel.outages
            << " outages\n";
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

// ---------------------------------------------------------------------------------------------
TEST(BagWriter, WrittenBagReadsBackWithTheSameSamples) {
  const fs::path dir = scratchDir("roundtrip");
  const fs::path bag_path = dir / "drive.bag";
  SimSourceOptions options;
  options.emit_no_fix = true;
  auto source = SimSource::fromFile(scenarioPath("smoke"), options);
  std::vector<SensorMessage> written;
  {
    BagWriter bag(bag_path.string());
    BagExtrinsics extrinsics;
    extrinsics.body_to_lidar = source->simulation().lidar().bodyToLidar();
    bag.writeStaticTransforms(extrinsics, source->timeSpan().first);
    const Time stop = source->timeSpan().first + 2.05;
    while (auto msg = source->next()) {
      if (stampOf(msg->payload) > stop) break;
      bag.write(*msg);
      const auto* fix = std::get_if<GnssFix>(&msg->payload);
      if (!fix || fix->isValid()) written.push_back(*msg);  // the reader skips NO_FIX
    }
    bag.close();
  }
  std::map<std::string, std::string> types;
  for (const auto& t : BagSource::listTopics(bag_path.string())) types[t.topic] = t.datatype;
  EXPECT_EQ(types["/tf_static"], "tf2_msgs/TFMessage");
  EXPECT_EQ(types["/velodyne_points"], "sensor_msgs/PointCloud2");
  EXPECT_EQ(types["/gnss/vel"], "geometry_msgs/TwistWithCovarianceStamped");
  TopicMap topics;
  topics.topic_by_role = {{"imu", "/imu/data"}, {"gnss_fix", "/gnss/fix"},
                          {"gnss_velocity", "/gnss/vel"}, {"lidar", "/velodyne_points"}};
  BagSource reader(bag_path.string(), topics);
  std::vector<SensorMessage> read;
  while (auto msg = reader.next()) read.push_back(*msg);
  ASSERT_EQ(read.size(), written.size());
  // Equal stamps of different topics may come back in either order: compare stream by stream.
  const auto byStream = [](std::vector<SensorMessage>& messages) {
    std::stable_sort(messages.begin(), messages.end(),
                     [](const SensorMessage& a, const SensorMessage& b) { return a.stream < b.stream; });
  };
  byStream(read);
  byStream(written);
  size_t points = 0;
  for (size_t i = 0; i < read.size(); ++i) {
    ASSERT_EQ(read[i].stream, written[i].stream) << i;
    ASSERT_NEAR(stampOf(read[i].payload), stampOf(written[i].payload), 1e-6);
    if (const auto* imu = std::get_if<ImuSample>(&read[i].payload)) {
      EXPECT_EQ(imu->specific_force_mps2, std::get<ImuSample>(written[i].payload).specific_force_mps2);
      EXPECT_FALSE(imu->has_orientation);
    } else if (const auto* fix = std::get_if<GnssFix>(&read[i].payload)) {
      const auto& w = std::get<GnssFix>(written[i].payload);
      EXPECT_EQ(fix->latitude_deg, w.latitude_deg);
      EXPECT_EQ(fix->height_m, w.height_m);
      EXPECT_EQ(fix->status, w.status);
      EXPECT_EQ(fix->covariance_enu_m2, w.covariance_enu_m2);
    } else if (const auto* v = std::get_if<GnssVelocity>(&read[i].payload)) {
      EXPECT_EQ(v->velocity_enu_mps, std::get<GnssVelocity>(written[i].payload).velocity_enu_mps);
    } else if (const auto* scan = std::get_if<std::shared_ptr<const LidarScan>>(&read[i].payload)) {
      const auto& w = *std::get<std::shared_ptr<const LidarScan>>(written[i].payload);
      ASSERT_EQ((*scan)->points.size(), w.points.size());
      EXPECT_TRUE((*scan)->has_point_time);
      EXPECT_EQ((*scan)->frame_id, w.frame_id);
      for (size_t k = 0; k < w.points.size(); ++k) {
        const LidarPoint &a = (*scan)->points[k], &b = w.points[k];
        ASSERT_TRUE(a.x == b.x && a.y == b.y && a.z == b.z && a.intensity == b.intensity) << k;
        ASSERT_EQ(a.ring, b.ring);
        ASSERT_EQ(a.time_offset_s, b.time_offset_s);
      }
      points += w.points.size();
    }
  }
  EXPECT_GT(points, 10000u);
}

// ---------------------------------------------------------------------------------------------
TEST(SimCommand, WritesAllFiveOutputsAndASmallBag) {
  const fs::path& dir = smokeOutputs();
  for (const char* name : {"drive.bag", "reference.csv", "segments.csv", "world.pcd", "world.bt"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  // The budget for smoke.yaml (~13.5 s at 0.4 deg: ~1.3 M returns of 22 bytes).
  EXPECT_LE(fs::file_size(dir / "drive.bag"), 30u * 1000u * 1000u);
  std::map<std::string, std::string> types;
  for (const auto& t : BagSource::listTopics((dir / "drive.bag").string()))
    types[t.topic] = t.datatype;
  EXPECT_EQ(types["/imu/data"], "sensor_msgs/Imu");
  EXPECT_EQ(types["/gnss/fix"], "sensor_msgs/NavSatFix");
  EXPECT_EQ(types["/tf_static"], "tf2_msgs/TFMessage");
  std::ifstream bt((dir / "world.bt").string());
  std::string first_line;
  std::getline(bt, first_line);
  EXPECT_NE(first_line.find("Octomap"), std::string::npos) << first_line;
}

TEST(SimCommand, ReferenceIsTheTruthAtAtLeast50Hz) {
  const fs::path& dir = smokeOutputs();
  const Trajectory reference = readTrajectoryCsv((dir / "reference.csv").string());
  const Simulation simulation = Simulation::fromFile(scenarioPath("smoke"));
  const ScenarioHeader& h = simulation.scenario().header;
  ASSERT_GT(reference.size(), 100u);
  EXPECT_LE(reference[1].time_s - reference[0].time_s, 1.0 / 50.0 + 1e-9);
  EXPECT_NEAR(reference.front().time_s, h.start_time_s, 1e-6);
  const Datum datum =
      Datum::fromOrigin({h.origin_latitude_deg, h.origin_longitude_deg, h.origin_height_m});
  const TrajectoryRecord& mid = reference[reference.size() / 2];
  const VehicleState truth = simulation.route().stateAt(mid.time_s - h.start_time_s);
  EXPECT_LT((datum.toEnu(mid.position) - truth.position_enu_m).norm(), 1e-3);
}

TEST(SimCommand, SegmentsMatchTheRoute) {
  const fs::path& dir = smokeOutputs();
  const Simulation simulation = Simulation::fromFile(scenarioPath("smoke"));
  const auto segments = simulation.segments();
  std::ifstream file((dir / "segments.csv").string());
  std::string line;
  std::getline(file, line);
  EXPECT_EQ(line, "start_s,end_s,label");
  size_t i = 0;
  while (std::getline(file, line)) {
    std::stringstream s(line);
    std::string start, end, label;
    std::getline(s, start, ',');
    std::getline(s, end, ',');
    std::getline(s, label);
    ASSERT_LT(i, segments.size());
    const double t0 = simulation.scenario().header.start_time_s;
    EXPECT_NEAR(std::stod(start), t0 + segments[i].t_start_s, 1e-3);
    EXPECT_NEAR(std::stod(end), t0 + segments[i].t_end_s, 1e-3);
    EXPECT_EQ(label, segments[i].label);
    ++i;
  }
  EXPECT_EQ(i, segments.size());
  EXPECT_GE(i, 2u);  // smoke: canyon, then the busy intersection
}

/** RMS of the horizontal_m column of an errors_<solution>.csv. */
double horizontalRms(const fs::path& errors_csv) {
  std::ifstream in(errors_csv.string());
  std::string line;
  std::getline(in, line);
  double sum = 0.0;
  size_t n = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (cells.size() < 8) continue;
    const double h = std::stod(cells[6]);  // time,E,N,U,along,cross,horizontal,spatial
    sum += h * h;
    ++n;
  }
  return n ? std::sqrt(sum / n) : INFINITY;
}

TEST(SimCommand, InsGnssFiNdtRunsOnTheSimulatedLoopAndStaysBounded) {
  // The first 50 s of the default loop (static start, open sky, the feature-poor street): the
  // filter aligns, the window starts once the prior settled, and the NDT registers scans.
  const fs::path dir = scratchDir("run_ndt_scenario");
  std::ifstream loop(scenarioPath("urban_loop"));
  std::ofstream short_loop((dir / "urban_loop_50s.yaml").string());
  for (std::string line; std::getline(loop, line);)
    short_loop << (line.rfind("duration_s:", 0) == 0 ? "duration_s: 50" : line) << "\n";
  short_loop.close();
  const int code = runProgram("run --pipeline " + test::sourceDir() +
                                  "/launch_cfg/pipelines/ins_gnss_fi_ndt.yaml --scenario " +
                                  (dir / "urban_loop_50s.yaml").string() + " --out " +
                                  dir.string() + " --quiet",
                              dir / "run.log");
  ASSERT_EQ(code, 0) << std::ifstream((dir / "run.log").string()).rdbuf();
  std::ifstream summary((dir / "run_summary.txt").string());
  const std::string text((std::istreambuf_iterator<char>(summary)), {});
  const size_t at = text.find("scans_matched=");
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_GE(std::stoi(text.substr(at + 14)), 40) << text;  // measured: 66 of 500
  const double ndt = horizontalRms(dir / "errors_ndt.csv");
  const double prior = horizontalRms(dir / "errors_ins_gnss_fi.csv");
  std::cout << "[ measured ] urban_loop 50 s: 2D RMSE ndt " << ndt << " m, prior " << prior
            << " m\n";
  EXPECT_LT(prior, 1.0);  // measured 0.41 m
  EXPECT_LT(ndt, 1.5);    // measured 0.73 m (a 2 m excursion in the feature-poor street)
}

TEST(SimCommand, RunWithAScenarioReportsAgainstTheTruth) {
  const fs::path dir = scratchDir("run_scenario");
  const int code = runProgram("run --pipeline " + test::sourceDir() +
                                  "/launch_cfg/pipelines/gnss_only.yaml --scenario " +
                                  scenarioPath("smoke") + " --out " + dir.string() + " --quiet",
                              dir / "run.log");
  ASSERT_EQ(code, 0) << std::ifstream((dir / "run.log").string()).rdbuf();
  for (const char* name : {"trajectory.csv", "reference.csv", "report.md", "report.json"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  EXPECT_EQ(runProgram("run --pipeline " + test::sourceDir() +
                           "/launch_cfg/pipelines/gnss_only.yaml --scenario a.yaml --bag b.bag "
                           "--out " + dir.string(), dir / "usage.log"),
            2);
}
