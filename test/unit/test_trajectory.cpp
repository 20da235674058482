/** @brief Trajectory files: the shared reference CSV format and TUM, round trips and errors. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/trajectory.h>

#include "test_paths.h"

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace ins_ndt_fdie;

namespace {

std::string tempFile(const std::string& name) { return ::testing::TempDir() + "/" + name; }

Trajectory sampleTrajectory() {
  Trajectory t;
  for (int i = 0; i < 5; ++i) {
    TrajectoryRecord r;
    r.time_s = 1533226488.397 + 0.05 * i;
    r.position = {37.721000009 + 1e-6 * i, -122.472299089, 31.6392 - 0.01 * i};
    r.vel_east_mps = 0.29, r.vel_north_mps = 7.93, r.vel_up_mps = -0.11;
    r.roll_deg = 1.6681, r.pitch_deg = -4.3010, r.heading_deg = 1.4078 + i;
    t.push_back(r);
  }
  return t;
}

}  // namespace

TEST(TrajectoryCsv, ReadsTheSharedReferenceFiles) {
  const std::string path =
      ins_ndt_fdie::test::sharedDataDir() + "/real/comma2k19_highway/reference.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data absent: " << path;
  const Trajectory t = readTrajectoryCsv(path);
  ASSERT_GT(t.size(), 1000u);
  EXPECT_NEAR(t.front().time_s, 1533226488.3970, 1e-6);
  EXPECT_NEAR(t.front().position.latitude_deg, 37.721000009, 1e-12);
  EXPECT_NEAR(t.front().heading_deg, 1.4078, 1e-9);
}

TEST(TrajectoryCsv, WriteReadRoundTrip) {
  const Trajectory t = sampleTrajectory();
  const std::string path = tempFile("round_trip.csv");
  writeTrajectoryCsv(path, t, "test");
  const Trajectory back = readTrajectoryCsv(path);
  ASSERT_EQ(back.size(), t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(back[i].time_s, t[i].time_s, 1e-4);
    EXPECT_LT(enuDifference(t[i].position, back[i].position).norm(), 1e-3);
    EXPECT_NEAR(back[i].heading_deg, t[i].heading_deg, 1e-4);
  }
}

TEST(TrajectoryCsv, UnknownFieldsAreNan) {
  Trajectory t(1);
  t[0].time_s = 10.0;
  t[0].position = {1, 2, 3};
  const std::string path = tempFile("nan_fields.csv");
  writeTrajectoryCsv(path, t);
  const Trajectory back = readTrajectoryCsv(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_TRUE(std::isnan(back[0].heading_deg));
  EXPECT_TRUE(std::isnan(back[0].vel_east_mps));
}

TEST(TrajectoryCsv, BadFilesGiveErrorsNamingFileAndLine) {
  const std::string path = tempFile("bad.csv");
  std::ofstream(path) << "# header\n1,2,3,4,5,6,7,8,9,10\n2,2,3,4,5,6,7,8,9\n";
  try {
    readTrajectoryCsv(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "1,2,3,4,5,6,7,8,9,10\n1,2,3,4,5,6,7,8,9,10\n";
  EXPECT_THROW(readTrajectoryCsv(path), std::runtime_error);  // time does not increase
  std::ofstream(path) << "1,2,x,4,5,6,7,8,9,10\n";
  EXPECT_THROW(readTrajectoryCsv(path), std::runtime_error);
  EXPECT_THROW(readTrajectoryCsv(tempFile("does_not_exist.csv")), std::runtime_error);
}

TEST(TrajectoryTum, RoundTripKeepsPositionAndAttitude) {
  const Trajectory t = sampleTrajectory();
  const Datum datum = Datum::fromOrigin(t.front().position);
  const std::string path = tempFile("round_trip.tum");
  writeTrajectoryTum(path, t, datum);
  const Trajectory back = readTrajectoryTum(path, datum);
  ASSERT_EQ(back.size(), t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_LT(enuDifference(t[i].position, back[i].position).norm(), 1e-3);
    EXPECT_NEAR(back[i].roll_deg, t[i].roll_deg, 1e-6);
    EXPECT_NEAR(back[i].pitch_deg, t[i].pitch_deg, 1e-6);
    EXPECT_NEAR(back[i].heading_deg, t[i].heading_deg, 1e-6);
  }
}
