/** @brief BagSource and PointCloud2 decoding on single corrupt messages: each costs itself only. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/bag_source.h>

#include <pointcloud2_decoding.h>
#include <ros_message_bounds.h>
#include "bag_fixtures.h"

#include <ros/message_traits.h>
#include <std_msgs/String.h>

#include <cstring>
#include <filesystem>
#include <fstream>

using namespace ins_ndt_fdie;

namespace {

std::string tempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

TopicMap driveTopics() {
  TopicMap t;
  t.topic_by_role = {{"gnss_fix", "/gnss/fix"}, {"imu", "/imu/data"}, {"lidar", "/points"}};
  t.required_roles = {"gnss_fix"};
  return t;
}

/** The connection header of a std_msgs/String publisher (a connection of its own). */
boost::shared_ptr<ros::M_string> stringConnectionHeader() {
  auto header = boost::make_shared<ros::M_string>();
  (*header)["type"] = ros::message_traits::datatype<std_msgs::String>();
  (*header)["md5sum"] = ros::message_traits::md5sum<std_msgs::String>();
  (*header)["message_definition"] = ros::message_traits::definition<std_msgs::String>();
  (*header)["callerid"] = "/intruder";
  (*header)["latching"] = "0";
  return header;
}

std_msgs::String text(const std::string& s) {
  std_msgs::String m;
  m.data = s;
  return m;
}

struct ReadCounts {
  size_t fixes = 0, imus = 0, scans = 0;
  InputStats stats;
};

ReadCounts readAll(const std::string& path) {
  ReadCounts c;
  BagSource source(path, driveTopics());
  while (auto m = source.next()) {
    if (std::holds_alternative<GnssFix>(m->payload)) ++c.fixes;
    if (std::holds_alternative<ImuSample>(m->payload)) ++c.imus;
    if (std::holds_alternative<std::shared_ptr<const LidarScan>>(m->payload)) ++c.scans;
  }
  c.stats = source.stats();
  return c;
}

/** 10 s: fixes 1 Hz, IMU 10 Hz, scans 2 Hz; `corrupt` writes the bad messages at 5 s. */
template <class Corrupt>
std::string writeDrive(const std::string& name, Corrupt corrupt) {
  const std::string path = tempPath(name);
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  for (int i = 0; i < 100; ++i) {
    const double t = 1000.0 + 0.1 * i;
    bag.write("/imu/data", ros::Time(t), test::makeImu(t));
    if (i % 10 == 0) bag.write("/gnss/fix", ros::Time(t), test::makeFix(t, 22.3, 114.1, 5.0));
    if (i % 5 == 0) bag.write("/points", ros::Time(t), test::makeCloud(t, 20));
    if (i == 50) corrupt(bag, t + 0.05);
  }
  bag.close();
  return path;
}

}  // namespace

TEST(BagBadMessages, AStringWrittenUnderTheFixConnectionCostsOneMessage) {
  // rosbag reuses a topic's connection: the String's bytes are read as a NavSatFix.
  const std::string path = writeDrive("string_on_fix.bag", [](rosbag::Bag& bag, double t) {
    bag.write("/gnss/fix", ros::Time(t), text("not a fix"));
  });
  const ReadCounts c = readAll(path);
  EXPECT_EQ(c.fixes, 10u);
  EXPECT_EQ(c.imus, 100u);
  EXPECT_EQ(c.scans, 20u);
  EXPECT_EQ(c.stats.skipped("/gnss/fix", "undecodable_message"), 1u) << c.stats.summary();
  EXPECT_EQ(c.stats.totalSkipped(), 1u) << c.stats.summary();
}

TEST(BagBadMessages, MessagesOfAnotherTypeOnARoleTopicAreSkippedAndCounted) {
  const std::string path = writeDrive("string_connection.bag", [](rosbag::Bag& bag, double t) {
    bag.write("/imu/data", ros::Time(t), text("not an imu"), stringConnectionHeader());
    bag.write("/points", ros::Time(t), text("not a cloud"), stringConnectionHeader());
  });
  const ReadCounts c = readAll(path);
  EXPECT_EQ(c.imus, 100u);
  EXPECT_EQ(c.scans, 20u);
  EXPECT_EQ(c.stats.skipped("/imu/data", "wrong_message_type"), 1u) << c.stats.summary();
  EXPECT_EQ(c.stats.skipped("/points", "wrong_message_type"), 1u) << c.stats.summary();
  const auto topics = BagSource::listTopics(path);
  const auto imu = std::find_if(topics.begin(), topics.end(),
                                [](const BagTopicInfo& t) { return t.topic == "/imu/data"; });
  ASSERT_NE(imu, topics.end());
  EXPECT_EQ(imu->datatype, "sensor_msgs/Imu + std_msgs/String");
}

TEST(BagBadMessages, ATopicWithOnlyTheWrongTypeIsStillAnError) {
  const std::string path = tempPath("only_strings.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("/gnss/fix", ros::Time(1000.0), text("a"));
  }
  try {
    BagSource source(path, driveTopics());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("has type std_msgs/String"), std::string::npos)
        << e.what();
  }
}

TEST(BagBadMessages, ACloudWhoseSizesOverflow32BitsIsAnUndecodableScan) {
  // width * point_step = 2^32 + 16 wraps to 16 in 32 bits: 16 bytes seemed to be enough.
  const std::string path = writeDrive("overflow_cloud.bag", [](rosbag::Bag& bag, double t) {
    sensor_msgs::PointCloud2 cloud = test::makeCloud(t, 1);
    cloud.width = (1u << 28) + 1;
    cloud.height = 1;
    cloud.point_step = 16;
    cloud.row_step = 16;
    cloud.fields.resize(4);  // x y z intensity, all inside 16 bytes
    cloud.data.assign(16, 0);
    bag.write("/points", ros::Time(t), cloud);
  });
  const ReadCounts c = readAll(path);
  EXPECT_EQ(c.scans, 20u);
  EXPECT_EQ(c.stats.skipped("/points", skip_reason::kUndecodableScan), 1u) << c.stats.summary();
}

TEST(PointCloud2Decoding, SizeProductsAreCheckedIn64Bits) {
  sensor_msgs::PointCloud2 cloud = test::makeCloud(1.0, 1);
  cloud.point_step = 16;
  cloud.fields.resize(4);
  cloud.data.assign(16, 0);
  cloud.width = (1u << 28) + 1, cloud.height = 1, cloud.row_step = 16;
  EXPECT_FALSE(decodePointCloud2(cloud).error.empty()) << "width * point_step wraps";
  cloud.width = 1, cloud.height = (1u << 28) + 1, cloud.row_step = 16;
  EXPECT_FALSE(decodePointCloud2(cloud).error.empty()) << "row_step * height wraps";
  cloud.width = 1, cloud.height = 1;
  EXPECT_TRUE(decodePointCloud2(cloud).error.empty());
}

TEST(PointCloud2Decoding, RingValuesOutsideUint16AreRingZero) {
  sensor_msgs::PointCloud2 cloud = test::makeCloud(1.0, 2);
  cloud.fields[4].datatype = sensor_msgs::PointField::FLOAT32;  // ring as float, 4 bytes
  cloud.fields[5].offset = 20;
  cloud.point_step = 24, cloud.row_step = 48;
  cloud.data.assign(48, 0);
  const float ring_values[2] = {-3.0f, 1e9f};
  std::memcpy(cloud.data.data() + 16, &ring_values[0], 4);
  std::memcpy(cloud.data.data() + 24 + 16, &ring_values[1], 4);
  const auto d = decodePointCloud2(cloud);
  ASSERT_EQ(d.scan.points.size(), 2u);
  EXPECT_EQ(d.scan.points[0].ring, 0);
  EXPECT_EQ(d.scan.points[1].ring, 0);
}

namespace {

template <class Message>
std::vector<uint8_t> serialized(const Message& m) {
  std::vector<uint8_t> bytes(ros::serialization::serializationLength(m));
  ros::serialization::OStream stream(bytes.data(), static_cast<uint32_t>(bytes.size()));
  ros::serialization::serialize(stream, m);
  return bytes;
}

void setU32(std::vector<uint8_t>& bytes, size_t at, uint32_t value) {
  std::memcpy(bytes.data() + at, &value, 4);
}

}  // namespace

TEST(RosMessageBounds, ALengthPrefixBeyondTheBytesIsCaughtBeforeAnyAllocation) {
  const sensor_msgs::PointCloud2 cloud = test::makeCloud(1.0, 4);
  std::vector<uint8_t> bytes = serialized(cloud);
  EXPECT_TRUE(pointCloud2LengthsFit(bytes.data(), bytes.size()));
  EXPECT_TRUE(headerLengthFits(bytes.data(), bytes.size()));
  EXPECT_FALSE(pointCloud2LengthsFit(bytes.data(), bytes.size() - 1)) << "cut by one byte";
  std::vector<uint8_t> huge_frame_id = bytes;
  setU32(huge_frame_id, 12, 0x7fffffffu);  // after seq, stamp.sec, stamp.nsec
  EXPECT_FALSE(headerLengthFits(huge_frame_id.data(), huge_frame_id.size()));
  EXPECT_FALSE(pointCloud2LengthsFit(huge_frame_id.data(), huge_frame_id.size()));
  std::vector<uint8_t> huge_data = bytes;
  setU32(huge_data, bytes.size() - 1 - cloud.data.size() - 4, 0x7fffffffu);  // data's length
  EXPECT_TRUE(headerLengthFits(huge_data.data(), huge_data.size()));
  EXPECT_FALSE(pointCloud2LengthsFit(huge_data.data(), huge_data.size()));
}

TEST(BagBadMessages, ACloudWithACorruptLengthPrefixIsSkippedWithoutAllocatingIt) {
  // Written with a recognisable data length, then that length is corrupted in the file.
  const std::string path = writeDrive("corrupt_length.bag", [](rosbag::Bag& bag, double t) {
    bag.write("/points", ros::Time(t), test::makeCloud(t, 21));  // 21 * 22 = 462 bytes of data
  });
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const std::string row_steps("\xce\x01\x00\x00\xce\x01\x00\x00", 8);  // row_step, data length
  const size_t at = bytes.find(row_steps);
  ASSERT_NE(at, std::string::npos);
  file.seekp(static_cast<std::streamoff>(at + 4));
  file.write("\xff\xff\xff\x7f", 4);
  file.close();
  const ReadCounts c = readAll(path);
  EXPECT_EQ(c.scans, 20u);
  EXPECT_EQ(c.stats.skipped("/points", "undecodable_message"), 1u) << c.stats.summary();
}

TEST(PointCloud2Decoding, ACloudOfNoColumnsAndABillionRowsIsEmptyAtOnce) {
  // Found by fuzz_pointcloud2: width 0, row_step 0 passes the size check for any height.
  sensor_msgs::PointCloud2 cloud = test::makeCloud(1.0, 1);
  cloud.width = 0, cloud.height = 1459617946u, cloud.row_step = 0;
  const auto d = decodePointCloud2(cloud);
  EXPECT_TRUE(d.error.empty());
  EXPECT_TRUE(d.scan.points.empty());
}

TEST(BagBadMessages, ABagCutMidWayIsReadUpToTheCutThenAnError) {
  for (const auto compression :
       {rosbag::compression::Uncompressed, rosbag::compression::LZ4, rosbag::compression::BZ2}) {
    SCOPED_TRACE(static_cast<int>(compression));
    const std::string path = tempPath("cut.bag");
    {
      rosbag::Bag bag(path, rosbag::bagmode::Write);
      bag.setCompression(compression);
      bag.setChunkThreshold(2048);  // many chunks: the cut leaves the first ones whole
      for (int i = 0; i < 200; ++i) {
        const double t = 1000.0 + 0.1 * i;
        bag.write("/imu/data", ros::Time(t), test::makeImu(t));
        if (i % 10 == 0) bag.write("/gnss/fix", ros::Time(t), test::makeFix(t, 22.3, 114.1, 5.0));
      }
    }
    std::filesystem::resize_file(path, std::filesystem::file_size(path) * 6 / 10);
    BagSource source(path, driveTopics());
    size_t imus = 0, fixes = 0;
    double last_t = 0.0;
    std::string error;
    try {
      while (auto m = source.next()) {
        imus += std::holds_alternative<ImuSample>(m->payload);
        fixes += std::holds_alternative<GnssFix>(m->payload);
        last_t = stampOf(m->payload);
      }
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
    EXPECT_NE(error.find("cut.bag: the bag could not be read to the end"), std::string::npos)
        << error;
    EXPECT_GT(imus, 60u) << "the whole chunks before the cut";
    EXPECT_LT(imus, 200u);
    EXPECT_GT(fixes, 5u);
    EXPECT_GT(last_t, 1006.0);
    EXPECT_EQ(source.stats().totalSkipped(), 0u) << source.stats().summary();
  }
}
