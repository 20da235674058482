/** @brief Solutions streamed to their trajectory files (SolutionFiles, SolutionRecorder's sink):
 *  the files equal those written from every epoch held in memory, and nothing is held. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/attitude.h>
#include <ins_ndt_fdie/events.h>
#include <ins_ndt_fdie/pipeline.h>
#include <ins_ndt_fdie/solution_files.h>

#include <mrpt/system/CObservable.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace ins_ndt_fdie;

namespace {

const Geodetic kOrigin{22.99666, 120.22241, 40.0};

NavSolution epoch(const std::string& solution, double t, bool attitude = true) {
  NavSolution s;
  s.solution = solution;
  s.state.t = t;
  s.state.position_enu_m = Eigen::Vector3d(3.0 * t, -1.0 * t, 0.1 * t);
  s.state.velocity_enu_mps = Eigen::Vector3d(3.0, -1.0, 0.1);
  s.state.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * t, Eigen::Vector3d::UnitZ()));
  s.has_velocity = true;
  s.has_attitude = attitude;
  return s;
}

std::string contents(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string freshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/** The rows of a TUM file (8 numbers each), the header skipped. */
std::vector<std::vector<double>> tumRows(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(f, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    rows.emplace_back(8);
    for (double& v : rows.back()) fields >> v;
  }
  return rows;
}

/** Publishes events to the observers (the recorder) as a pipeline's plugin does. */
class EventSource : public mrpt::system::CObservable {
 public:
  void publish(const NavSolution& s) { publishEvent(NavSolutionEvent(s)); }
};

}  // namespace

TEST(SolutionFiles, StreamedFilesEqualTheFilesWrittenFromEveryEpoch) {
  // Epochs of two solutions, interleaved, the first ones before the datum is set, one repeated
  // and one going back in time (both skipped as trajectoryOf skips them).
  std::vector<NavSolution> primary, other;
  for (int k = 0; k < 50; ++k) primary.push_back(epoch("fused", 100.0 + 0.1 * k));
  for (int k = 0; k < 20; ++k) other.push_back(epoch("ndt", 100.05 + 0.25 * k, k % 2 == 0));
  primary.insert(primary.begin() + 30, primary[29]);
  other.insert(other.begin() + 10, epoch("ndt", 100.0));

  Datum datum;  // unset: the first epochs wait for it
  const std::string dir = freshDir("solution_files_stream");
  SolutionFiles files(dir, "fused", datum);
  size_t i = 0, j = 0;
  while (i < primary.size() || j < other.size()) {
    if (i == 5) {
      EXPECT_EQ(files.waiting(), 5u + j);
      datum.setIfUnset(kOrigin);
    }
    if (i < primary.size()) files.add(primary[i++]);
    if (j < other.size() && (j * 2 < i || i == primary.size())) files.add(other[j++]);
  }
  EXPECT_EQ(files.waiting(), 0u);
  EXPECT_EQ(files.finish(), (std::vector<std::string>{"fused", "ndt"}));
  EXPECT_EQ(files.rowsWritten("fused"), 50u);
  EXPECT_EQ(files.rowsWritten("ndt"), 20u);

  const std::string batch = freshDir("solution_files_batch");
  writeTrajectoryCsv(batch + "/fused.csv", trajectoryOf(primary, datum), "solution: fused");
  writeTrajectoryTum(batch + "/fused.tum", trajectoryOf(primary, datum), datum);
  writeTrajectoryCsv(batch + "/ndt.csv", trajectoryOf(other, datum), "solution: ndt");
  writeTrajectoryTum(batch + "/ndt.tum", trajectoryOf(other, datum), datum);
  EXPECT_EQ(files.csvPath("fused"), dir + "/trajectory.csv");
  EXPECT_EQ(files.csvPath("ndt"), dir + "/trajectory_ndt.csv");
  EXPECT_EQ(contents(dir + "/trajectory.csv"), contents(batch + "/fused.csv"));
  EXPECT_EQ(contents(dir + "/trajectory.tum"), contents(batch + "/fused.tum"));
  EXPECT_EQ(contents(dir + "/trajectory_ndt.csv"), contents(batch + "/ndt.csv"));
  EXPECT_EQ(contents(dir + "/trajectory_ndt.tum"), contents(batch + "/ndt.tum"));
}

TEST(SolutionFiles, WithoutADatumOnlyTheMapFrameTumIsWritten) {
  // A pipeline without GNSS (LiDAR odometry) never sets the datum: its epochs go to the .tum
  // files in the map frame at finish(), no geodetic .csv.
  Datum datum;
  const std::string dir = freshDir("solution_files_no_datum");
  SolutionFiles files(dir, "fused", datum);
  files.add(epoch("ndt", 1.0, false));
  files.add(epoch("fused", 1.0));
  files.add(epoch("fused", 2.0));
  files.add(epoch("fused", 2.0));  // not later: skipped
  EXPECT_TRUE(files.finish().empty());
  EXPECT_EQ(files.writtenInMapFrame(), (std::vector<std::string>{"fused", "ndt"}));
  EXPECT_FALSE(std::filesystem::exists(dir + "/trajectory.csv"));
  std::ifstream tum(dir + "/trajectory.tum");
  std::string header;
  std::getline(tum, header);
  EXPECT_NE(header.find("map frame"), std::string::npos) << header;
  const std::vector<std::vector<double>> rows = tumRows(dir + "/trajectory.tum");
  ASSERT_EQ(rows.size(), 2u);
  const Eigen::Quaterniond q = epoch("fused", 2.0).state.attitude;
  const std::vector<double> expected = {2.0, 6.0, -2.0, 0.2, q.x(), q.y(), q.z(), q.w()};
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(rows[1][i], expected[i], 1e-6) << i;
  const std::vector<std::vector<double>> ndt = tumRows(dir + "/trajectory_ndt.tum");
  ASSERT_EQ(ndt.size(), 1u);
  EXPECT_EQ(ndt[0], (std::vector<double>{1.0, 3.0, -1.0, 0.1, 0, 0, 0, 1}));  // identity attitude
}

TEST(SolutionRecorder, WithASinkEpochsAreCountedAndHandedOnNotKept) {
  EventSource source;
  SolutionRecorder kept, streamed;
  std::vector<double> sunk;
  streamed.streamTo([&sunk](const NavSolution& s) { sunk.push_back(s.state.t); });
  kept.observeBegin(source);
  streamed.observeBegin(source);
  for (int k = 0; k < 10; ++k) source.publish(epoch(k % 2 ? "a" : "b", k));
  EXPECT_EQ(kept.solutions().at("a").size(), 5u);
  EXPECT_EQ(kept.epochCounts().at("a"), 5u);
  EXPECT_TRUE(streamed.solutions().empty());
  EXPECT_EQ(streamed.epochCounts().at("a"), 5u);
  EXPECT_EQ(streamed.epochCounts().at("b"), 5u);
  EXPECT_EQ(sunk.size(), 10u);
  kept.observeEnd(source);
  streamed.observeEnd(source);
}
