/** @brief Tests of the bag writer and the sim command: its files, the truth and runs on them. */
#include "sim_outputs_test_support.h"

#include <gtest/gtest.h>

using namespace ins_ndt_fdie;
using namespace ins_ndt_fdie::sim;
using namespace ins_ndt_fdie::sim_test;
namespace fs = std::filesystem;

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
  topics.topic_by_role = {{"imu", "/imu/data"},
                          {"gnss_fix", "/gnss/fix"},
                          {"gnss_velocity", "/gnss/vel"},
                          {"lidar", "/velodyne_points"}};
  BagSource reader(bag_path.string(), topics);
  std::vector<SensorMessage> read;
  while (auto msg = reader.next()) read.push_back(*msg);
  ASSERT_EQ(read.size(), written.size());
  // Equal stamps of different topics may come back in either order: compare stream by stream.
  const auto byStream = [](std::vector<SensorMessage>& messages) {
    std::stable_sort(
        messages.begin(), messages.end(),
        [](const SensorMessage& a, const SensorMessage& b) { return a.stream < b.stream; });
  };
  byStream(read);
  byStream(written);
  size_t points = 0;
  for (size_t i = 0; i < read.size(); ++i) {
    ASSERT_EQ(read[i].stream, written[i].stream) << i;
    ASSERT_NEAR(stampOf(read[i].payload), stampOf(written[i].payload), 1e-6);
    if (const auto* imu = std::get_if<ImuSample>(&read[i].payload)) {
      EXPECT_EQ(imu->specific_force_mps2,
                std::get<ImuSample>(written[i].payload).specific_force_mps2);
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
  const int code =
      runProgram("run --pipeline " + test::sourceDir() +
                     "/launch_cfg/pipelines/ins_gnss_fi_ndt.yaml --scenario " +
                     (dir / "urban_loop_50s.yaml").string() + " --out " + dir.string() + " --quiet",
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
                           "--out " +
                           dir.string(),
                       dir / "usage.log"),
            2);
}
