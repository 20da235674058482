/** @brief `ins_ndt_fdie run` end to end: GNSS-only on written bags with known errors and bad input.
 */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/geodesy.h>
#include <ins_ndt_fdie/trajectory.h>

#include "bag_fixtures.h"
#include "test_paths.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace ins_ndt_fdie;
namespace fs = std::filesystem;

namespace {

const Geodetic kOrigin{22.3, 114.1, 5.0};
const Eigen::Vector3d kFixOffsetEnu(1.0, -2.0, 0.5);  // fix - reference [m]

struct RunResult {
  int exit_code = -1;
  std::string output;  ///< stdout + stderr
};

RunResult runProgram(const std::string& args) {
  const std::string log = ::testing::TempDir() + "/run_output.txt";
  const std::string cmd = test::programPath() + " " + args + " > " + log + " 2>&1";
  RunResult r;
  const int status = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream f(log);
  std::stringstream s;
  s << f.rdbuf();
  r.output = s.str();
  return r;
}

std::string pipelinePath() { return test::sourceDir() + "/launch_cfg/pipelines/gnss_only.yaml"; }

/** Reference: 20 s eastward at 5 m/s, 10 Hz. Bag: fixes at 1 Hz offset by kFixOffsetEnu. */
struct StraightDrive {
  std::string bag, reference, dir;
  explicit StraightDrive(const std::string& name, double reference_time_shift_s = 0.0) {
    dir = ::testing::TempDir() + "/" + name;
    fs::create_directories(dir);
    bag = dir + "/drive.bag", reference = dir + "/reference.csv";
    const Datum datum = Datum::fromOrigin(kOrigin);
    Trajectory ref;
    for (int i = 0; i <= 200; ++i) {
      TrajectoryRecord r;
      r.time_s = 1000.0 + 0.1 * i + reference_time_shift_s;
      r.position = datum.toGeodetic(Eigen::Vector3d(0.5 * i, 0.0, 0.0));
      r.vel_east_mps = 5.0, r.vel_north_mps = 0.0, r.vel_up_mps = 0.0;
      r.roll_deg = 0.0, r.pitch_deg = 0.0, r.heading_deg = 90.0;
      ref.push_back(r);
    }
    writeTrajectoryCsv(reference, ref);
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    for (int s = 0; s <= 20; ++s) {
      const Geodetic g = datum.toGeodetic(Eigen::Vector3d(5.0 * s, 0.0, 0.0) + kFixOffsetEnu);
      b.write("/gnss/fix", ros::Time(1000.0 + s),
              test::makeFix(1000.0 + s, g.latitude_deg, g.longitude_deg, g.height_m));
    }
  }
};

std::vector<std::vector<double>> readCsvRows(const std::string& path) {
  std::vector<std::vector<double>> rows;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#' || line.find("time_s") != std::string::npos) continue;
    std::vector<double> row;
    std::stringstream s(line);
    std::string field;
    while (std::getline(s, field, ',')) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST(RunGnssOnly, ReproducesAKnownFixError) {
  StraightDrive drive("known_error");
  const std::string out = drive.dir + "/out";
  const RunResult r = runProgram("run --pipeline " + pipelinePath() + " --bag " + drive.bag +
                                 " --reference " + drive.reference + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* file : {"trajectory.csv", "trajectory.tum", "report.md", "report.json",
                           "errors_gnss_only.csv", "run_summary.txt"})
    EXPECT_TRUE(fs::exists(out + "/" + file)) << file;
  EXPECT_EQ(readTrajectoryCsv(out + "/trajectory.csv").size(), 21u);
  const auto rows = readCsvRows(out + "/errors_gnss_only.csv");
  ASSERT_EQ(rows.size(), 21u);
  for (const auto& row : rows) {  // time, E, N, U, along, cross, 2D, 3D
    EXPECT_NEAR(row[1], 1.0, 1e-3);
    EXPECT_NEAR(row[2], -2.0, 1e-3);
    EXPECT_NEAR(row[3], 0.5, 1e-3);
    EXPECT_NEAR(row[4], 1.0, 1e-3) << "along = east error when heading east";
    EXPECT_NEAR(row[5], 2.0, 1e-3) << "south of an east-going vehicle is its right";
    EXPECT_NEAR(row[6], std::sqrt(5.0), 1e-3);
  }
  EXPECT_NE(r.output.find("| RMSE"), std::string::npos) << "prints the table: " << r.output;
  EXPECT_NE(r.output.find("progress: 100%"), std::string::npos) << r.output;
}

TEST(RunGnssOnly, ReferenceThatDoesNotOverlapIsAClearError) {
  StraightDrive drive("no_overlap", 5000.0);
  const RunResult r =
      runProgram("run --pipeline " + pipelinePath() + " --bag " + drive.bag + " --reference " +
                 drive.reference + " --out " + drive.dir + "/out");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("does not overlap"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(drive.dir + "/out/trajectory.csv")) << "output is never lost";
}

TEST(RunGnssOnly, MissingTopicErrorListsTheBagsTopics) {
  StraightDrive drive("missing_topic");
  const RunResult r = runProgram("run --pipeline " + pipelinePath() + " --bag " + drive.bag +
                                 " --topic gnss_fix=/fix --out " + drive.dir + "/out");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("'/fix'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("/gnss/fix (sensor_msgs/NavSatFix, 21 msgs)"), std::string::npos)
      << r.output;
}

TEST(RunGnssOnly, MissingBagAndUsageErrors) {
  RunResult r = runProgram("run --pipeline " + pipelinePath() + " --bag /nonexistent.bag --out " +
                           ::testing::TempDir() + "/x");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent.bag"), std::string::npos) << r.output;
  r = runProgram("run --pipeline " + pipelinePath() + " --out /tmp/x --bogus 1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown option '--bogus'"), std::string::npos) << r.output;
  r = runProgram("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
}

TEST(RunGnssOnly, BadMessagesAreSkippedCountedAndReported) {
  const std::string dir = ::testing::TempDir() + "/bad_messages";
  fs::create_directories(dir);
  const std::string bag = dir + "/bad.bag";
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    for (int i = 0; i < 5; ++i)
      b.write("/gnss/fix", ros::Time(100.0 + i),
              test::makeFix(100.0 + i, 22.3, 114.1 + 1e-5 * i, 5));
    b.write("/gnss/fix", ros::Time(106), test::makeFix(104.0, 22.3, 114.1, 5));     // duplicate
    b.write("/gnss/fix", ros::Time(107), test::makeFix(102.5, 22.3, 114.1, 5));     // backwards
    b.write("/gnss/fix", ros::Time(108), test::makeFix(105.0, 22.3, INFINITY, 5));  // non-finite
  }
  const RunResult r =
      runProgram("run --pipeline " + pipelinePath() + " --bag " + bag + " --out " + dir + "/out");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream f(dir + "/out/run_summary.txt");
  std::stringstream s;
  s << f.rdbuf();
  const std::string summary = s.str();
  EXPECT_NE(summary.find("/gnss/fix: duplicate_stamp: 1"), std::string::npos) << summary;
  EXPECT_NE(summary.find("/gnss/fix: stamp_backwards: 1"), std::string::npos) << summary;
  EXPECT_NE(summary.find("/gnss/fix: non_finite: 1"), std::string::npos) << summary;
  EXPECT_NE(summary.find("solution gnss_only: 5 epochs"), std::string::npos) << summary;
}

TEST(RunGnssOnly, RawlogSourceWithOneReceiverSelected) {
  const std::string rawlog = "/usr/share/mrpt/datasets/test_rtk_path.rawlog";
  if (!test::exists(rawlog)) GTEST_SKIP() << "mrpt-common dataset absent: " << rawlog;
  const std::string out = ::testing::TempDir() + "/rawlog_out";
  const RunResult r = runProgram("run --pipeline " + pipelinePath() + " --rawlog " + rawlog +
                                 " --topic gnss_fix=GPS_RTK_FRONT_L --out " + out + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(readTrajectoryCsv(out + "/trajectory.csv").size(), 307u);
  EXPECT_NE(r.output.find("solution gnss_only: 307 epochs"), std::string::npos) << r.output;
}
