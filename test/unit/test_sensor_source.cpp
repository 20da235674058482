/** @brief Input hygiene: non-finite, duplicate, backwards and late messages are counted skips. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/sensor_source.h>

#include <cmath>

using namespace ins_ndt_fdie;

namespace {

SensorMessage imuAt(double t, const std::string& stream = "/imu") {
  ImuSample s;
  s.t = t;
  s.specific_force_mps2 = {0, 0, 9.8};
  return {stream, s};
}

SensorMessage fixAt(double t) {
  GnssFix f;
  f.t = t;
  f.status = GnssFixStatus::kSingle;
  return {"/fix", f};
}

std::vector<double> drain(TimeOrderingBuffer& buffer) {
  std::vector<double> stamps;
  while (auto m = buffer.popAny()) stamps.push_back(stampOf(m->payload));
  return stamps;
}

}  // namespace

TEST(TimeOrderingBuffer, SortsAcrossStreamsWithinTheWindow) {
  InputStats stats;
  TimeOrderingBuffer buffer(0.5, &stats);
  buffer.push(imuAt(1.0));
  buffer.push(imuAt(1.1));
  buffer.push(fixAt(0.95));  // arrives late, but within the window
  buffer.push(imuAt(1.2));
  EXPECT_FALSE(buffer.popReady().has_value()) << "nothing is older than newest - window yet";
  EXPECT_EQ(drain(buffer), (std::vector<double>{0.95, 1.0, 1.1, 1.2}));
  EXPECT_EQ(stats.totalSkipped(), 0u);
  EXPECT_EQ(stats.accepted("/imu"), 3u);
}

TEST(TimeOrderingBuffer, PopsReadyMessagesOnceTheWindowHasPassed) {
  InputStats stats;
  TimeOrderingBuffer buffer(0.5, &stats);
  buffer.push(imuAt(1.0));
  buffer.push(imuAt(1.6));
  auto first = buffer.popReady();
  ASSERT_TRUE(first.has_value());
  EXPECT_DOUBLE_EQ(stampOf(first->payload), 1.0);
  EXPECT_FALSE(buffer.popReady().has_value());
}

TEST(TimeOrderingBuffer, CountsNonFiniteDuplicateBackwardsAndLateMessages) {
  InputStats stats;
  TimeOrderingBuffer buffer(0.5, &stats);
  buffer.push(imuAt(1.0));
  auto bad = imuAt(1.05);
  std::get<ImuSample>(bad.payload).angular_rate_radps.x() = NAN;
  buffer.push(bad);
  buffer.push(imuAt(std::numeric_limits<double>::infinity()));
  buffer.push(imuAt(1.0));  // duplicate stamp
  buffer.push(imuAt(0.9));  // backwards within the stream
  buffer.push(imuAt(2.0));
  ASSERT_TRUE(buffer.popReady().has_value());  // pops 1.0
  buffer.push(fixAt(0.8));                     // older than what was already delivered
  EXPECT_EQ(stats.skipped("/imu", "non_finite"), 2u);
  EXPECT_EQ(stats.skipped("/imu", "duplicate_stamp"), 1u);
  EXPECT_EQ(stats.skipped("/imu", "stamp_backwards"), 1u);
  EXPECT_EQ(stats.skipped("/fix", "out_of_order"), 1u);
  EXPECT_EQ(stats.totalSkipped(), 5u);
  EXPECT_EQ(drain(buffer), (std::vector<double>{2.0}));
  EXPECT_NE(stats.summary().find("/imu: duplicate_stamp: 1"), std::string::npos) << stats.summary();
}

TEST(TimeOrderingBuffer, EqualStampsOfDifferentStreamsAreKept) {
  InputStats stats;
  TimeOrderingBuffer buffer(0.0, &stats);
  buffer.push(imuAt(1.0));
  ASSERT_TRUE(buffer.popReady().has_value());
  buffer.push(fixAt(1.0));
  EXPECT_EQ(stats.totalSkipped(), 0u);
  EXPECT_EQ(drain(buffer).size(), 1u);
}

TEST(TimeOrderingBuffer, NonFiniteFixesAndScansAreSkipped) {
  InputStats stats;
  TimeOrderingBuffer buffer(0.5, &stats);
  auto fix = fixAt(1.0);
  std::get<GnssFix>(fix.payload).latitude_deg = NAN;
  buffer.push(fix);
  auto scan = std::make_shared<LidarScan>();
  scan->t = NAN;
  buffer.push({"/lidar", std::shared_ptr<const LidarScan>(scan)});
  EXPECT_EQ(stats.skipped("/fix", "non_finite"), 1u);
  EXPECT_EQ(stats.skipped("/lidar", "non_finite"), 1u);
  EXPECT_TRUE(buffer.empty());
}

TEST(StaticTransforms, LookupChainsThroughTheCommonRoot) {
  auto translation = [](double x, double y, double z) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(x, y, z);
    return t;
  };
  Eigen::Isometry3d lidar = translation(0.3, 0.0, 1.3);
  lidar.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const std::vector<StaticTransform> tree = {{"base_link", "velodyne", lidar},
                                             {"base_link", "imu_link", translation(0, 0, 0.1)},
                                             {"base_link", "gnss_link", translation(-0.2, 0, 1.5)}};
  const auto direct = lookupStaticTransform(tree, "base_link", "velodyne");
  ASSERT_TRUE(direct.has_value());
  EXPECT_TRUE(direct->isApprox(lidar));
  const auto across = lookupStaticTransform(tree, "imu_link", "gnss_link");
  ASSERT_TRUE(across.has_value());
  EXPECT_LT((across->translation() - Eigen::Vector3d(-0.2, 0, 1.4)).norm(), 1e-12);
  const auto inverse = lookupStaticTransform(tree, "velodyne", "base_link");
  ASSERT_TRUE(inverse.has_value());
  EXPECT_TRUE((*inverse * lidar).isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_FALSE(lookupStaticTransform(tree, "base_link", "camera").has_value());
  EXPECT_FALSE(lookupStaticTransform({}, "base_link", "velodyne").has_value());
}

/** Parameter: whether the fix arrives before the IMU sample of the same stamp. */
class EqualStampArrival : public ::testing::TestWithParam<bool> {};

TEST_P(EqualStampArrival, PopsInStreamOrderWhateverTheArrivalOrder) {
  InputStats stats;
  TimeOrderingBuffer buffer(0.5, &stats);
  if (GetParam()) buffer.push(fixAt(1.0));
  buffer.push(imuAt(1.0));
  if (!GetParam()) buffer.push(fixAt(1.0));
  std::vector<std::string> streams;
  while (auto m = buffer.popAny()) streams.push_back(m->stream);
  EXPECT_EQ(streams, (std::vector<std::string>{"/fix", "/imu"}));
}

INSTANTIATE_TEST_SUITE_P(TimeOrderingBuffer, EqualStampArrival, ::testing::Bool());
