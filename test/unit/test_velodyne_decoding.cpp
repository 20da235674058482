/** @brief The Velodyne decoder on the real VLP-16 rotation of the Debian rawlog. */
#include "rawlog_test_support.h"

#include <gtest/gtest.h>

using namespace ins_ndt_fdie;
using namespace ins_ndt_fdie::rawlog_test;

TEST(VelodyneDecoding, RealScanPointCountRingsAndRanges) {
  SKIP_WITHOUT(kVlp16Rawlog);
  const auto observation = readFirstVelodyneScan(kVlp16Rawlog);
  ASSERT_TRUE(observation);
  VelodyneDecodeStats dropped;
  const LidarScan scan =
      decodeVelodyneScan(*observation, loadVelodyneCalibration("VLP16"), {}, &dropped);

  EXPECT_EQ(scan.frame_id, "Velodyne1_SCAN");
  EXPECT_TRUE(scan.has_point_time);
  EXPECT_DOUBLE_EQ(scan.t, mrpt::Clock::toDouble(observation->timestamp));
  EXPECT_NEAR(scan.t, 1519637061.085268, 1e-5);  // 2018-02-26, satellite-stamped
  EXPECT_EQ(scan.points.size(), 11305u);         // 75 packets x 384 returns, most hit something
  EXPECT_GT(scan.points.size(), 10000u);
  EXPECT_EQ(dropped.non_finite_points, 0u);
  EXPECT_EQ(dropped.late_points, 0u);

  const auto rings = pointsByRing(scan);
  EXPECT_EQ(rings.size(), 16u);
  for (const auto& [ring, points] : rings) {
    EXPECT_LT(ring, 16);
    EXPECT_GT(points.size(), 400u) << "ring " << ring;
  }
  for (const auto& point : scan.points) {
    const double range = std::sqrt(point.x * point.x + point.y * point.y + point.z * point.z);
    ASSERT_GE(range, 0.3);
    ASSERT_LE(range, 130.0);
  }
}

TEST(VelodyneDecoding, RealScanElevationMatchesCalibrationPerRing) {
  SKIP_WITHOUT(kVlp16Rawlog);
  const auto observation = readFirstVelodyneScan(kVlp16Rawlog);
  ASSERT_TRUE(observation);
  const auto calibration = loadVelodyneCalibration("VLP16");
  const LidarScan scan = decodeVelodyneScan(*observation, calibration);

  // The beam elevations of the calibration, lowest first: ring r must have the r-th one.
  std::vector<double> elevations_deg;
  for (const auto& laser : calibration.laser_corrections) {
    elevations_deg.push_back(laser.verticalCorrection);
  }
  std::sort(elevations_deg.begin(), elevations_deg.end());
  ASSERT_EQ(elevations_deg.size(), 16u);
  EXPECT_DOUBLE_EQ(elevations_deg.front(), -15.0);
  EXPECT_DOUBLE_EQ(elevations_deg.back(), 15.0);
  for (const auto& point : scan.points) {
    const double elevation_deg = std::atan2(point.z, std::hypot(point.x, point.y)) / kDeg;
    ASSERT_NEAR(elevation_deg, elevations_deg[point.ring], 0.3) << "ring " << point.ring;
  }
}

TEST(VelodyneDecoding, RealScanTimesIncreaseWithAzimuthWithinRing) {
  SKIP_WITHOUT(kVlp16Rawlog);
  const auto observation = readFirstVelodyneScan(kVlp16Rawlog);
  ASSERT_TRUE(observation);
  const LidarScan scan = decodeVelodyneScan(*observation, loadVelodyneCalibration("VLP16"));

  float latest_s = 0.f;
  for (const auto& point : scan.points) {
    ASSERT_GE(point.time_offset_s, 0.f);
    ASSERT_LE(point.time_offset_s, 0.11f);
    latest_s = std::max(latest_s, point.time_offset_s);
  }
  EXPECT_FLOAT_EQ(scan.points.front().time_offset_s, 0.f);  // the first laser of the scan
  EXPECT_NEAR(latest_s, 0.0995, 0.001);                     // one rotation at 600 rpm

  size_t pairs = 0, later = 0, clockwise = 0;
  for (const auto& [ring, points] : pointsByRing(scan)) {
    for (size_t i = 1; i < points.size(); ++i) {
      ++pairs;
      later += points[i].time_offset_s > points[i - 1].time_offset_s;
      const double turn =
          std::remainder(clockwiseAzimuth(points[i]) - clockwiseAzimuth(points[i - 1]), 2.0 * M_PI);
      clockwise += turn > 0.0 && turn < 5.0 * kDeg;  // larger gaps: no return in between
    }
    // Rotation rate from the ring's first to last point: 600 rpm = 3600 deg/s.
    const double swept = std::remainder(
        clockwiseAzimuth(points.back()) - clockwiseAzimuth(points.front()), 2.0 * M_PI);
    const double duration_s = points.back().time_offset_s - points.front().time_offset_s;
    const double swept_deg = (swept < 0.0 ? swept + 2.0 * M_PI : swept) / kDeg;
    EXPECT_NEAR(swept_deg / duration_s, 3600.0, 30.0) << "ring " << ring;
  }
  EXPECT_EQ(later, pairs);
  EXPECT_GT(clockwise, pairs * 99 / 100);
}

TEST(VelodyneDecoding, XmlCalibrationEqualsBuiltInVlp16) {
  SKIP_WITHOUT(kVlp16Rawlog);
  SKIP_WITHOUT(kVlp16Xml);
  const auto observation = readFirstVelodyneScan(kVlp16Rawlog);
  ASSERT_TRUE(observation);
  const LidarScan built_in = decodeVelodyneScan(*observation, loadVelodyneCalibration("VLP16"));
  const LidarScan from_xml = decodeVelodyneScan(*observation, loadVelodyneCalibration(kVlp16Xml));
  ASSERT_EQ(from_xml.points.size(), built_in.points.size());
  for (size_t i = 0; i < built_in.points.size(); ++i) {
    ASSERT_EQ(from_xml.points[i].ring, built_in.points[i].ring);
    ASSERT_FLOAT_EQ(from_xml.points[i].z, built_in.points[i].z);
  }
}

TEST(VelodyneDecoding, EmbeddedCalibrationIsUsedWhenNoneGiven) {
  SKIP_WITHOUT(kVlp16Rawlog);
  const auto observation = readFirstVelodyneScan(kVlp16Rawlog);
  ASSERT_TRUE(observation);
  ASSERT_EQ(observation->calibration.laser_corrections.size(), 16u);
  const LidarScan embedded = decodeVelodyneScan(*observation, loadVelodyneCalibration(""));
  const LidarScan built_in = decodeVelodyneScan(*observation, loadVelodyneCalibration("VLP16"));
  EXPECT_EQ(embedded.points.size(), built_in.points.size());
}

TEST(VelodyneDecoding, RingsRankLasersByElevation) {
  // VLP-16 laser ids alternate -15, +1, -13, +3, ... deg: the ROS driver's ring order.
  const auto rings = ringsByElevation(loadVelodyneCalibration("VLP16"));
  const std::vector<uint16_t> expected = {0, 8, 1, 9, 2, 10, 3, 11, 4, 12, 5, 13, 6, 14, 7, 15};
  EXPECT_EQ(rings, expected);
}

TEST(VelodyneDecoding, UnknownModelOrMissingFileThrows) {
  try {
    loadVelodyneCalibration("VLP99");
    FAIL() << "no exception";
  } catch (const VelodyneCalibrationError& error) {
    EXPECT_NE(std::string(error.what()).find("VLP99"), std::string::npos) << error.what();
  }
  EXPECT_THROW(loadVelodyneCalibration("/nonexistent/calib.xml"), VelodyneCalibrationError);
  const std::string not_xml = tempPath("not_a_calibration.xml");
  std::ofstream(not_xml) << "hello";
  EXPECT_THROW(loadVelodyneCalibration(not_xml), VelodyneCalibrationError);
}

TEST(VelodyneDecoding, CalibrationOfOtherModelThrows) {
  SKIP_WITHOUT(kVlp16Rawlog);
  const auto observation = readFirstVelodyneScan(kVlp16Rawlog);
  ASSERT_TRUE(observation);
  // 32 lasers on VLP-16 packets (model id 0x22) would decode silently wrong in MRPT.
  EXPECT_THROW(decodeVelodyneScan(*observation, loadVelodyneCalibration("HDL32")),
               VelodyneCalibrationError);
}
