/** @brief The NdtMatcher plugin in a pipeline: the real outdoor scan pair, bad scans, deskew. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/pcd_file.h>
#include <ins_ndt_fdie/pipeline.h>

#include "echo_plugin.h"
#include "scan_preprocessing.h"
#include "test_paths.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

using namespace ins_ndt_fdie;
using mrpt::containers::yaml;

namespace {

Eigen::Matrix4d readMatrix(const std::string& path) {
  std::ifstream f(path);
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) f >> m(i / 4, i % 4);
  return m;
}

std::shared_ptr<const LidarScan> scanAt(LidarScan scan, double t) {
  scan.t = t;
  return std::make_shared<const LidarScan>(std::move(scan));
}

Pipeline odometryPipeline(const std::string& extra_params = "",
                          const std::string& output_dir = "") {
  const std::string text =
      "name: t\nsolutions: {primary: ndt}\nplugins:\n"
      "  - module: libins_ndt_fdie_ndt_matcher.so\n"
      "    class_name: ins_ndt_fdie::NdtMatcher\n"
      "    params: {prior: constant_velocity, lever_arm_body_to_lidar_m: [0, 0, 0],"
      " write_per_scan_csv: " +
      std::string(output_dir.empty() ? "false" : "true") + extra_params + "}\n";
  return Pipeline(PipelineConfig::fromYaml(yaml::FromText(text), "inline.yaml"), output_dir);
}

/** Two walls and a floor, a scene NDT can register. */
LidarScan roomScan() {
  LidarScan room;
  for (int i = 0; i < 4000; ++i) {
    const float a = static_cast<float>(i % 100) * 0.2f, b = static_cast<float>(i / 100) * 0.1f;
    LidarPoint p;
    if (i % 3 == 0)
      p.x = 8.f, p.y = a - 10.f, p.z = b;
    else if (i % 3 == 1)
      p.x = a - 10.f, p.y = 6.f, p.z = b;
    else
      p.x = a - 10.f, p.y = b * 3.f - 6.f, p.z = -1.5f;
    room.points.push_back(p);
  }
  return room;
}

/** The fields of one CSV line (quoted fields may hold commas; "" is a quote). */
std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"' && quoted && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

}  // namespace

TEST(NdtMatcherPlugin, RegistersTheRealOutdoorPairToTheReference) {
  const std::string dir = test::sharedDataDir() + "/real/scan_pair_outdoor";
  if (!test::exists(dir)) GTEST_SKIP() << "shared data absent: " << dir;
  const LidarScan target = readPcdFile(dir + "/251370668.pcd");
  const LidarScan source = readPcdFile(dir + "/251371071.pcd");
  ASSERT_EQ(target.points.size(), 69088u);
  Pipeline pipeline = odometryPipeline();
  ins_ndt_fdie_test::VectorSource input(
      {{"/lidar", scanAt(target, 10.0)}, {"/lidar", scanAt(source, 10.1)}});
  pipeline.run(input);
  const auto& poses = pipeline.recorder().solutions().at("ndt");
  ASSERT_EQ(poses.size(), 2u);
  const Eigen::Matrix4d reference = readMatrix(dir + "/relative.txt");
  Eigen::Isometry3d estimated = Eigen::Isometry3d::Identity();
  estimated.translation() = poses[1].state.position_enu_m;
  estimated.linear() = poses[1].state.attitude.toRotationMatrix();
  const Eigen::Isometry3d error = Eigen::Isometry3d(reference).inverse() * estimated;
  // Measured: 2.1 cm, 0.16 deg (ground points height-only; with them in full 2.5 cm, 0.14 deg).
  EXPECT_LT(error.translation().norm(), 0.03) << "translation error [m]";
  EXPECT_LT(Eigen::AngleAxisd(error.linear()).angle() * 180.0 / M_PI, 0.2) << "rotation [deg]";
  const HealthReport h = pipeline.plugins()[0]->health();
  EXPECT_EQ(h.values.at("scans_converged"), "1");
}

TEST(NdtMatcherPlugin, EmptyAndTinyScansAreFlaggedNotCrashes) {
  const LidarScan room = roomScan();
  LidarScan tiny;
  tiny.points.resize(5);
  Pipeline pipeline = odometryPipeline();
  ins_ndt_fdie_test::VectorSource input({{"/lidar", scanAt(room, 1.0)},
                                         {"/lidar", scanAt(LidarScan{}, 1.1)},
                                         {"/lidar", scanAt(tiny, 1.2)},
                                         {"/lidar", scanAt(room, 1.3)}});
  pipeline.run(input);
  const auto& poses = pipeline.recorder().solutions().at("ndt");
  ASSERT_EQ(poses.size(), 4u);
  const HealthReport h = pipeline.plugins()[0]->health();
  EXPECT_EQ(h.values.at("scans_matched"), "3");
  EXPECT_EQ(h.values.at("scans_converged"), "1") << "only the last room scan converges";
  EXPECT_LT(poses[3].state.position_enu_m.norm(), 0.01);
}

TEST(NdtMatcherPlugin, PerScanCsvHasEveryResultFieldOfEveryScan) {
  const std::string out = ::testing::TempDir() + "/ndt_csv_test";
  std::filesystem::remove_all(out);
  const LidarScan room = roomScan();
  LidarScan tiny;
  tiny.points.resize(5);
  {
    Pipeline pipeline = odometryPipeline("", out);
    ins_ndt_fdie_test::VectorSource input({{"/lidar", scanAt(room, 1.0)},
                                           {"/lidar", scanAt(room, 1.1)},
                                           {"/lidar", scanAt(tiny, 1.2)}});
    pipeline.run(input);
  }  // the plugin closes its CSV
  std::ifstream f(out + "/ndt_scans_ndt.csv");
  ASSERT_TRUE(f.good()) << "no per-scan CSV in " << out;
  std::string line;
  std::getline(f, line);
  const std::vector<std::string> header = csvFields(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  for (const char* name : {"reason", "detail", "qw", "qz", "prior_qw", "std_rz_deg", "nvtl",
                           "transformation_probability", "matched_points", "subset_iterations",
                           "overlap_iterations", "degenerate_directions", "total_ms"}) {
    EXPECT_GE(column(name), 0) << name;
  }
  std::vector<std::vector<std::string>> rows;
  while (std::getline(f, line)) rows.push_back(csvFields(line));
  ASSERT_EQ(rows.size(), 3u);  // one per scan, the skipped ones too
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), header.size()) << "every row has every column";
    Eigen::Vector4d q;
    for (int k = 0; k < 4; ++k) q[k] = std::stod(row[column("qw") + k]);
    EXPECT_NEAR(q.norm(), 1.0, 1e-6);
  }
  EXPECT_EQ(rows[0][column("reason")], "first_scan");
  EXPECT_EQ(rows[1][column("reason")], "converged");
  EXPECT_GT(std::stoi(rows[1][column("matched_points")]), 100);
  EXPECT_GT(std::stod(rows[1][column("transformation_probability")]), 0.0);
  EXPECT_EQ(rows[2][column("reason")], "too_few_points");
  EXPECT_NE(rows[2][column("detail")], "") << "a skip says why";
}

TEST(ScanPreprocessing, DeskewRecoversASweepTakenWhileMoving) {
  // The sensor moves +x at 10 m/s and yaws at 0.5 rad/s; points of a static wall x = 20 m.
  auto pose_at = [](Time t) -> std::optional<Eigen::Isometry3d> {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation() = Eigen::Vector3d(10.0 * t, 0, 0);
    p.linear() = Eigen::AngleAxisd(0.5 * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return p;
  };
  LidarScan scan;
  scan.t = 0.0;
  scan.has_point_time = true;
  std::vector<Eigen::Vector3d> truth;
  for (int i = 0; i <= 100; ++i) {
    const double dt = 0.001 * i;
    const Eigen::Vector3d world(20.0, -5.0 + 0.1 * i, 1.0);
    const Eigen::Vector3d local = pose_at(dt)->inverse() * world;  // what the sensor measured
    scan.points.push_back(
        {float(local.x()), float(local.y()), float(local.z()), 0.f, 0, float(dt)});
    truth.push_back(world);  // the sensor frame at t = 0 is the world frame
  }
  const DeskewOutcome d = deskewScan(scan, pose_at);
  ASSERT_TRUE(d.deskewed) << d.reason;
  for (size_t i = 0; i < truth.size(); ++i)
    EXPECT_LT((d.points[i].cast<double>() - truth[i]).norm(), 0.005) << i;
  LidarScan no_time = scan;
  no_time.has_point_time = false;
  EXPECT_FALSE(deskewScan(no_time, pose_at).deskewed);
}

TEST(ScanPreprocessing, RegionOfInterestAndMounting) {
  ScanPreprocessingParams p;
  PointCloudXYZ points = {{0.5f, 0, 0}, {2.0f, 0, -0.5f}, {10, 0, 0}, {100, 0, 0}, {10, 0, 50}};
  const PointCloudXYZ kept = extractRegionOfInterest(points, p);
  ASSERT_EQ(kept.size(), 1u);  // too close, inside the body box, kept, too far, too high
  EXPECT_FLOAT_EQ(kept[0].x(), 10.f);
  const Eigen::Isometry3d mount = mountingTransform({1.0, 0.0, 1.8}, {0.0, 0.0, 90.0});
  const Eigen::Isometry3d body = Eigen::Isometry3d(Eigen::Translation3d(100, 0, 0));
  const Eigen::Vector3d sensor_x_in_map =
      sensorInMap(body, mount).linear() * Eigen::Vector3d::UnitX();
  EXPECT_LT((sensorInMap(body, mount).translation() - Eigen::Vector3d(101, 0, 1.8)).norm(), 1e-12);
  EXPECT_LT((sensor_x_in_map - Eigen::Vector3d::UnitY()).norm(), 1e-12);
}
