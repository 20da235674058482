/** @brief BagSource on the shared real bags and on written bags with bad content. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/bag_source.h>

#include <bag_file_check.h>
#include <pointcloud2_decoding.h>
#include "bag_fixtures.h"
#include "test_paths.h"

#include <tf2_msgs/TFMessage.h>

#include <filesystem>
#include <fstream>

using namespace ins_ndt_fdie;
namespace fs = std::filesystem;

namespace {

std::string tempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

TopicMap gnssTopics() {
  TopicMap t;
  t.topic_by_role = {
      {"gnss_fix", "/gnss/fix"}, {"gnss_velocity", "/gnss/vel"}, {"imu", "/imu/data"}};
  t.required_roles = {"gnss_fix"};
  return t;
}

std::string errorOf(const std::string& bag, const TopicMap& topics) {
  try {
    BagSource source(bag, topics);
    while (source.next()) {
    }
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

/** A bag with fixes at 1 Hz, some of them bad, and IMU at 10 Hz. */
std::string writeBagWithBadInput() {
  const std::string path = tempPath("bad_input.bag");
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  for (int i = 0; i < 10; ++i) {
    const double t = 1000.0 + i;
    bag.write("/gnss/fix", ros::Time(t), test::makeFix(t, 22.3 + 1e-5 * i, 114.1, 5.0));
  }
  bag.write("/gnss/fix", ros::Time(1011), test::makeFix(1010.5, NAN, 114.1, 5.0));   // NaN latitude
  bag.write("/gnss/fix", ros::Time(1012), test::makeFix(1009.0, 22.3, 114.1, 5.0));  // duplicate
  bag.write("/gnss/fix", ros::Time(1013), test::makeFix(1005.0, 22.3, 114.1, 5.0));  // backwards
  bag.write("/gnss/fix", ros::Time(1014),
            test::makeFix(1011.0, 22.3, 114.1, 5.0, sensor_msgs::NavSatStatus::STATUS_NO_FIX));
  for (int i = 0; i < 100; ++i)
    bag.write("/imu/data", ros::Time(1000.0 + 0.1 * i), test::makeImu(1000.0 + 0.1 * i));
  bag.close();
  return path;
}

}  // namespace

TEST(BagSource, ReadsTheRealComma2k19Bag) {
  const std::string bag = test::sharedDataDir() + "/real/comma2k19_highway/drive.bag";
  if (!test::exists(bag)) GTEST_SKIP() << "shared data absent: " << bag;
  const auto topics = BagSource::listTopics(bag);
  ASSERT_GE(topics.size(), 5u) << BagSource::describeTopics(topics);
  TopicMap map = gnssTopics();
  map.topic_by_role["wheel_speed"] = "/vehicle/speed";
  BagSource source(bag, map);
  size_t imu = 0, fixes = 0, speeds = 0, velocities = 0;
  double last = -1;
  while (auto m = source.next()) {
    const double t = stampOf(m->payload);
    EXPECT_GE(t, last);
    last = t;
    if (std::holds_alternative<ImuSample>(m->payload)) ++imu;
    if (std::holds_alternative<GnssFix>(m->payload)) ++fixes;
    if (std::holds_alternative<WheelSpeed>(m->payload)) ++speeds;
    if (std::holds_alternative<GnssVelocity>(m->payload)) ++velocities;
  }
  EXPECT_NEAR(imu / 60.0, 104.0, 5.0) << "IMU rate [Hz]";
  EXPECT_NEAR(fixes / 60.0, 9.7, 1.0) << "fix rate [Hz]";
  EXPECT_GT(speeds, 4000u);
  EXPECT_GT(velocities, 500u);
  EXPECT_EQ(source.stats().accepted("/imu/data"), imu);
}

TEST(BagSource, MissingBagIsAnErrorNamingThePath) {
  EXPECT_NE(errorOf("/nonexistent/drive.bag", gnssTopics()).find("/nonexistent/drive.bag"),
            std::string::npos);
}

TEST(BagSource, MissingRequiredTopicListsTheBagsTopics) {
  const std::string bag = writeBagWithBadInput();
  TopicMap topics = gnssTopics();
  topics.topic_by_role["gnss_fix"] = "/fix";
  const std::string e = errorOf(bag, topics);
  EXPECT_NE(e.find("'/fix'"), std::string::npos) << e;
  EXPECT_NE(e.find("/gnss/fix (sensor_msgs/NavSatFix, 14 msgs)"), std::string::npos) << e;
  EXPECT_NE(e.find("/imu/data (sensor_msgs/Imu, 100 msgs)"), std::string::npos) << e;
}

TEST(BagSource, TopicOfTheWrongTypeIsAnError) {
  const std::string bag = writeBagWithBadInput();
  TopicMap topics = gnssTopics();
  topics.topic_by_role["gnss_fix"] = "/imu/data";
  EXPECT_NE(errorOf(bag, topics).find("has type sensor_msgs/Imu"), std::string::npos);
}

TEST(BagSource, TruncatedOrForeignFilesAreErrorsNotCrashes) {
  const std::string good = writeBagWithBadInput();
  const std::string truncated = tempPath("truncated.bag");
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_NE(errorOf(truncated, gnssTopics()).find("truncated.bag"), std::string::npos);
  const std::string text = tempPath("not_a_bag.bag");
  std::ofstream(text) << "hello\n";
  EXPECT_NE(errorOf(text, gnssTopics()).find("not_a_bag.bag"), std::string::npos);
}

/** A bag 2.0 file of one record whose header holds one field of `field_length` claimed bytes. */
std::string bagWithOneHeaderField(const std::string& name, uint32_t field_length) {
  const std::string field = "op=\x03";
  std::string header(4, '\0');
  std::copy_n(reinterpret_cast<const char*>(&field_length), 4, header.begin());
  header += field;
  const uint32_t header_length = static_cast<uint32_t>(header.size()), data_length = 0;
  const std::string path = tempPath(name);
  std::ofstream out(path, std::ios::binary);
  out << "#ROSBAG V2.0\n";
  out.write(reinterpret_cast<const char*>(&header_length), 4);
  out << header;
  out.write(reinterpret_cast<const char*>(&data_length), 4);
  return path;
}

TEST(BagRecordCheck, AHeaderFieldLongerThanItsHeaderIsFoundBeforeRosbagParsesIt) {
  // 4 + 4 header bytes: a field claiming 4 bytes fits, one claiming 458756 does not.
  EXPECT_EQ(bagRecordLengthError(bagWithOneHeaderField("header_field_overflow.bag", 458756)),
            "a field of the record header at byte 17 claims 458756 bytes, the header has 4 left");
  EXPECT_EQ(bagRecordLengthError(bagWithOneHeaderField("header_field_fits.bag", 4)), "");
}

TEST(BagRecordCheck, ABagWithAnOverlongHeaderFieldIsReadWithoutRosbagsParser) {
  // The damaged file goes to the chunk scanner (the messages before the damage: none here).
  const std::string bag = bagWithOneHeaderField("header_field_overflow_source.bag", 458756);
  size_t messages = 0;
  try {
    BagSource source(bag, gnssTopics());
    while (source.next()) ++messages;
  } catch (const std::runtime_error&) {  // a documented error is as good as no message
  }
  EXPECT_EQ(messages, 0u);
}

TEST(BagSource, BadMessagesAreSkippedAndCounted) {
  BagSource source(writeBagWithBadInput(), gnssTopics());
  size_t fixes = 0;
  while (auto m = source.next())
    if (std::holds_alternative<GnssFix>(m->payload)) ++fixes;
  EXPECT_EQ(fixes, 10u);
  const InputStats& s = source.stats();
  EXPECT_EQ(s.skipped("/gnss/fix", "non_finite"), 1u);
  EXPECT_EQ(s.skipped("/gnss/fix", "duplicate_stamp"), 1u);
  EXPECT_EQ(s.skipped("/gnss/fix", "stamp_backwards"), 1u);
  EXPECT_EQ(s.skipped("/gnss/fix", "no_fix_status"), 1u);
  EXPECT_EQ(s.accepted("/imu/data"), 100u);
}

TEST(PointCloud2Decoding, ReadsVelodyneFieldsAndDropsNonFinitePoints) {
  const auto d = decodePointCloud2(test::makeCloud(5.0, 100, true, true));
  ASSERT_TRUE(d.error.empty());
  EXPECT_EQ(d.scan.points.size(), 99u);
  EXPECT_EQ(d.non_finite_points, 1u);
  EXPECT_TRUE(d.scan.has_point_time);
  EXPECT_DOUBLE_EQ(d.scan.t, 5.0);
  const LidarPoint& p = d.scan.points[9];  // source index 10
  EXPECT_FLOAT_EQ(p.x, 10.0f);
  EXPECT_FLOAT_EQ(p.intensity, 7.0f);
  EXPECT_EQ(p.ring, 10);
  EXPECT_NEAR(p.time_offset_s, 0.01, 1e-6);
}

TEST(PointCloud2Decoding, CloudWithoutTimeIsOneInstantAndBrokenCloudsAreErrors) {
  const auto d = decodePointCloud2(test::makeCloud(5.0, 10, false));
  EXPECT_FALSE(d.scan.has_point_time);
  EXPECT_EQ(d.scan.points.size(), 10u);
  auto broken = test::makeCloud(5.0, 10);
  broken.data.resize(5);
  EXPECT_FALSE(decodePointCloud2(broken).error.empty());
  auto no_xyz = test::makeCloud(5.0, 10);
  no_xyz.fields.erase(no_xyz.fields.begin());
  EXPECT_FALSE(decodePointCloud2(no_xyz).error.empty());
}

TEST(BagSource, LidarScansFromABag) {
  const std::string path = tempPath("lidar.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("/velodyne_points", ros::Time(10.0), test::makeCloud(10.0, 50, true, true));
    bag.write("/velodyne_points", ros::Time(10.1), test::makeCloud(10.1, 50, false));
    bag.write("/velodyne_points", ros::Time(10.2), test::makeCloud(10.2, 0));
  }
  TopicMap topics;
  topics.topic_by_role["lidar"] = "/velodyne_points";
  BagSource source(path, topics);
  size_t scans = 0;
  while (auto m = source.next()) {
    ASSERT_TRUE(std::holds_alternative<std::shared_ptr<const LidarScan>>(m->payload));
    ++scans;
  }
  EXPECT_EQ(scans, 2u);
  EXPECT_EQ(source.stats().skipped("/velodyne_points", "non_finite_point"), 1u);
  EXPECT_EQ(source.stats().skipped("/velodyne_points", "no_point_time"), 1u);
  EXPECT_EQ(source.stats().skipped("/velodyne_points", "empty_scan"), 1u);
}

TEST(BagSource, ReadsStaticTransformsFromTfStatic) {
  const std::string path = tempPath("tf_static.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    tf2_msgs::TFMessage tf;
    geometry_msgs::TransformStamped t;
    t.header.frame_id = "base_link";
    t.child_frame_id = "velodyne";
    t.transform.translation.x = 0.3, t.transform.translation.z = 1.3;
    t.transform.rotation.w = std::cos(0.25), t.transform.rotation.z = std::sin(0.25);  // 0.5 rad
    tf.transforms.push_back(t);
    bag.write("/tf_static", ros::Time(1.0), tf);
    bag.write("/gnss/fix", ros::Time(1.0), test::makeFix(1.0, 22.3, 114.1, 5.0));
  }
  BagSource source(path, gnssTopics());
  const auto transforms = source.staticTransforms();
  ASSERT_EQ(transforms.size(), 1u);
  const auto lidar = lookupStaticTransform(transforms, "base_link", "velodyne");
  ASSERT_TRUE(lidar.has_value());
  EXPECT_NEAR(lidar->translation().z(), 1.3, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(lidar->linear()).angle(), 0.5, 1e-9);
}
