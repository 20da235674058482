/** @brief `inject` faults written into a small bag, read back with BagSource: each has its effect.
 */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/bag_source.h>

#include <bag_fault_injection.h>
#include "bag_fixtures.h"

#include <cmath>
#include <functional>

using namespace ins_ndt_fdie;

namespace {

std::string tempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

constexpr double kT0 = 1000.0;

/** 10 s: IMU 10 Hz, fixes 1 Hz (latitude + 1e-5 deg per second), scans 2 Hz of 20 points. */
const std::string& cleanDrive() {
  static const std::string path = [] {
    const std::string p = tempPath("clean_drive.bag");
    rosbag::Bag bag(p, rosbag::bagmode::Write);
    for (int i = 0; i < 100; ++i) {
      const double t = kT0 + 0.1 * i;
      bag.write("/imu/data", ros::Time(t), test::makeImu(t));
      if (i % 10 == 0)
        bag.write("/gnss/fix", ros::Time(t), test::makeFix(t, 22.3 + 1e-6 * i, 114.1, 5.0));
      if (i % 5 == 0) bag.write("/velodyne_points", ros::Time(t), test::makeCloud(t, 20));
    }
    return p;
  }();
  return path;
}

struct ReadBack {
  std::vector<ImuSample> imus;
  std::vector<GnssFix> fixes;
  std::vector<std::shared_ptr<const LidarScan>> scans;
  InputStats stats;
};

ReadBack readBack(const std::string& path) {
  TopicMap topics;
  topics.topic_by_role = {
      {"imu", "/imu/data"}, {"gnss_fix", "/gnss/fix"}, {"lidar", "/velodyne_points"}};
  BagSource source(path, topics);
  ReadBack r;
  while (auto m = source.next()) {
    if (auto* s = std::get_if<ImuSample>(&m->payload)) r.imus.push_back(*s);
    if (auto* f = std::get_if<GnssFix>(&m->payload)) r.fixes.push_back(*f);
    if (auto* c = std::get_if<std::shared_ptr<const LidarScan>>(&m->payload)) r.scans.push_back(*c);
  }
  r.stats = source.stats();
  return r;
}

struct FaultCase {
  std::string name;
  std::string spec;
  std::function<void(const ReadBack&)> check;
};

class BagFaultInjection : public ::testing::TestWithParam<FaultCase> {};

const std::vector<FaultCase> kCases = {
    {"gnss_outage", "gnss_outage:start=3,duration=4",
     [](const ReadBack& r) { EXPECT_EQ(r.fixes.size(), 6u); }},
    {"gnss_jump", "gnss_jump:start=3,duration=2,magnitude=40",
     [](const ReadBack& r) {
       ASSERT_EQ(r.fixes.size(), 10u);
       EXPECT_NEAR((r.fixes[3].latitude_deg - 22.3 - 3e-5) * 111320.0, 40.0, 1e-6);
       EXPECT_NEAR((r.fixes[5].latitude_deg - 22.3 - 5e-5) * 111320.0, 0.0, 1e-6);
     }},
    {"gnss_frozen", "gnss_frozen:start=3,duration=3",
     [](const ReadBack& r) {
       ASSERT_EQ(r.fixes.size(), 10u);
       EXPECT_EQ(r.fixes[5].latitude_deg, r.fixes[3].latitude_deg);
       EXPECT_NE(r.fixes[6].latitude_deg, r.fixes[3].latitude_deg);
       EXPECT_DOUBLE_EQ(r.fixes[5].t, kT0 + 5.0);
     }},
    {"imu_gap", "imu_gap:start=2,duration=1",
     [](const ReadBack& r) { EXPECT_EQ(r.imus.size(), 90u); }},
    {"imu_saturation", "imu_saturation:start=2,duration=1,magnitude=5",
     [](const ReadBack& r) {
       ASSERT_EQ(r.imus.size(), 100u);
       EXPECT_DOUBLE_EQ(r.imus[25].specific_force_mps2.z(), 5.0);
       EXPECT_DOUBLE_EQ(r.imus[35].specific_force_mps2.z(), 9.8);
     }},
    {"lidar_dropout", "lidar_dropout:start=2,duration=1",
     [](const ReadBack& r) { EXPECT_EQ(r.scans.size(), 18u); }},
    {"lidar_half_blocked", "lidar_half_blocked:start=2,duration=1,magnitude=0.5",
     [](const ReadBack& r) {
       ASSERT_EQ(r.scans.size(), 20u);
       EXPECT_FLOAT_EQ(r.scans[4]->points[2].y, 0.5f);  // y = 1 beyond the wall at 0.5 m
       EXPECT_FLOAT_EQ(r.scans[4]->points[2].x, 1.0f);  // (2, 1) scaled onto the wall
       EXPECT_FLOAT_EQ(r.scans[6]->points[2].y, 1.0f);
     }},
    {"scan_nan", "scan_nan:start=2",
     [](const ReadBack& r) {
       EXPECT_EQ(r.scans.size(), 19u);
       EXPECT_EQ(r.stats.skipped("/velodyne_points", skip_reason::kEmptyScan), 1u);
       EXPECT_EQ(r.stats.skipped("/velodyne_points", skip_reason::kNonFinitePoint), 20u);
     }},
    {"clock_jump", "clock_jump:start=2,duration=1,magnitude=50",
     [](const ReadBack& r) {
       EXPECT_EQ(r.stats.skipped("/imu/data", skip_reason::kStampJump), 10u) << r.stats.summary();
       EXPECT_EQ(r.imus.size(), 90u);
       EXPECT_EQ(r.fixes.size(), 10u);
       EXPECT_EQ(r.scans.size(), 20u);
     }},
    {"stamp_outlier", "stamp_outlier:start=5",
     [](const ReadBack& r) {
       EXPECT_EQ(r.stats.skipped("/imu/data", skip_reason::kStampJump), 1u) << r.stats.summary();
       EXPECT_EQ(r.imus.size(), 99u);
     }},
    {"duplicate", "duplicate:start=2,duration=1",
     [](const ReadBack& r) {
       EXPECT_EQ(r.stats.skipped("/imu/data", skip_reason::kDuplicateStamp), 10u);
       EXPECT_EQ(r.imus.size(), 100u);
     }},
    {"reorder", "reorder:start=2,duration=1",
     [](const ReadBack& r) {  // within one stream the later of a swapped pair wins
       EXPECT_EQ(r.stats.skipped("/imu/data", skip_reason::kStampBackwards), 5u);
       EXPECT_EQ(r.imus.size(), 95u);
     }},
    {"wrong_type", "wrong_type:start=5",
     [](const ReadBack& r) {
       EXPECT_EQ(r.stats.skipped("/gnss/fix", "undecodable_message"), 1u) << r.stats.summary();
       EXPECT_EQ(r.fixes.size(), 10u);
     }},
    {"bad_cloud", "bad_cloud:start=5",
     [](const ReadBack& r) {
       EXPECT_EQ(r.stats.skipped("/velodyne_points", skip_reason::kUndecodableScan), 1u);
       EXPECT_EQ(r.scans.size(), 20u);
     }},
};

}  // namespace

TEST_P(BagFaultInjection, TheFaultHasItsEffectAndCostsNothingElse) {
  const std::string out = tempPath("fault_" + GetParam().name + ".bag");
  const InjectionReport report =
      injectBagFaults(cleanDrive(), out, {parseBagFault(GetParam().spec)});
  EXPECT_EQ(report.messages_read, 130u);
  GetParam().check(readBack(out));
}

INSTANTIATE_TEST_SUITE_P(Faults, BagFaultInjection, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return info.param.name; });

TEST(BagFaultInjection, TruncationCutsTheFileAndTheReaderSaysSo) {
  const std::string out = tempPath("fault_truncated.bag");
  const InjectionReport report =
      injectBagFaults(cleanDrive(), out, {parseBagFault("truncate:magnitude=0.5")});
  EXPECT_GT(report.bytes_cut, 0u);
  try {
    readBack(out);
    FAIL() << "a truncated bag must be an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fault_truncated.bag"), std::string::npos) << e.what();
  }
}

TEST(BagFaultInjection, BadSpecsAreErrorsNamingTheProblem) {
  auto error = [](const std::string& spec) -> std::string {
    try {
      parseBagFault(spec);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error("gnss_teleport").find("unknown fault kind 'gnss_teleport'"), std::string::npos);
  EXPECT_NE(error("gnss_jump:magnitude=far").find("magnitude needs a number"), std::string::npos);
  EXPECT_NE(error("gnss_jump:size=3").find("unknown key 'size'"), std::string::npos);
  const BagFault f = parseBagFault("imu_gap:start=7.5,duration=5,topic=/imu");
  EXPECT_EQ(f.topic, "/imu");
  EXPECT_DOUBLE_EQ(f.start_s, 7.5);
  EXPECT_DOUBLE_EQ(f.duration_s, 5.0);
}
