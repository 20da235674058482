/** @brief RawlogSource on written rawlogs with known content. */
#include "rawlog_test_support.h"

#include <gtest/gtest.h>

using namespace ins_ndt_fdie;
using namespace ins_ndt_fdie::rawlog_test;

namespace {

constexpr double kT0 = 1600000000.0;
using ObjectList = std::vector<mrpt::serialization::CSerializable::Ptr>;

void writeRawlog(const std::string& path, const ObjectList& objects) {
  mrpt::io::CFileGZOutputStream out(path);
  auto archive = mrpt::serialization::archiveFrom(out);
  for (const auto& object : objects) archive << *object;
}

mrpt::obs::CObservationIMU::Ptr imuObservation(const std::string& label, double t,
                                               const Eigen::Vector3d& acceleration,
                                               const Eigen::Vector3d& rate) {
  using namespace mrpt::obs;
  auto imu = std::make_shared<CObservationIMU>();
  imu->sensorLabel = label;
  imu->timestamp = mrpt::Clock::fromDouble(t);
  imu->set(IMU_X_ACC, acceleration.x());
  imu->set(IMU_Y_ACC, acceleration.y());
  imu->set(IMU_Z_ACC, acceleration.z());
  imu->set(IMU_WX, rate.x());
  imu->set(IMU_WY, rate.y());
  imu->set(IMU_WZ, rate.z());
  return imu;
}

struct GgaSpec {
  uint8_t quality = 4;
  double altitude_m = 10.0;
  double undulation_m = 0.0;
  float hdop = 1.0f;
  double latitude_deg = 36.7;
};

mrpt::obs::CObservationGPS::Ptr ggaObservation(const std::string& label, double t,
                                               const GgaSpec& spec) {
  auto gps = std::make_shared<mrpt::obs::CObservationGPS>();
  gps->sensorLabel = label;
  gps->timestamp = mrpt::Clock::fromDouble(t);
  mrpt::obs::gnss::Message_NMEA_GGA gga;
  gga.fields.latitude_degrees = spec.latitude_deg;
  gga.fields.longitude_degrees = -4.47;
  gga.fields.fix_quality = spec.quality;
  gga.fields.altitude_meters = spec.altitude_m;
  gga.fields.geoidal_distance = spec.undulation_m;
  gga.fields.thereis_HDOP = true;
  gga.fields.HDOP = spec.hdop;
  gps->setMsg(gga);
  return gps;
}

void addRmc(mrpt::obs::CObservationGPS& gps, double knots, double course_deg, char validity) {
  mrpt::obs::gnss::Message_NMEA_RMC rmc;
  rmc.fields.speed_knots = knots;
  rmc.fields.direction_degrees = course_deg;
  rmc.fields.validity_char = validity;
  gps.setMsg(rmc);
}

std::vector<SensorMessage> readWritten(const std::string& name, const ObjectList& objects,
                                       InputStats* stats = nullptr) {
  const std::string path = tempPath(name);
  writeRawlog(path, objects);
  RawlogSource source(path);
  auto messages = readAll(source);
  if (stats) *stats = source.stats();
  return messages;
}

}  // namespace

TEST(RawlogSourceWritten, ImuIsRotatedIntoTheBodyFrame) {
  auto level = imuObservation("imu", kT0, {0.1, 0.2, 9.8}, {0.01, 0.02, 0.03});
  level->set(mrpt::obs::IMU_ORI_QUAT_W, 1.0);  // navigation frame undefined in MRPT: unused
  auto yawed = imuObservation("imu_yawed", kT0 + 0.01, {1.0, 0.0, 9.8}, {0.1, 0.0, 0.0});
  yawed->sensorPose = mrpt::poses::CPose3D(0.5, 0.0, 0.2, M_PI / 2, 0.0, 0.0);  // x -> left
  const auto messages = readWritten("imu.rawlog", {level, yawed});
  ASSERT_EQ(messages.size(), 2u);
  const auto& first = std::get<ImuSample>(messages[0].payload);
  EXPECT_EQ(messages[0].stream, "imu");
  EXPECT_NEAR(first.t, kT0, 1e-6);
  EXPECT_TRUE(first.specific_force_mps2.isApprox(Eigen::Vector3d(0.1, 0.2, 9.8)));
  EXPECT_TRUE(first.angular_rate_radps.isApprox(Eigen::Vector3d(0.01, 0.02, 0.03)));
  EXPECT_FALSE(first.has_orientation);
  const auto& second = std::get<ImuSample>(messages[1].payload);
  EXPECT_LT((second.specific_force_mps2 - Eigen::Vector3d(0.0, 1.0, 9.8)).norm(), 1e-9);
  EXPECT_LT((second.angular_rate_radps - Eigen::Vector3d(0.0, 0.1, 0.0)).norm(), 1e-9);
}

TEST(RawlogSourceWritten, GgaQualityHeightAndCovariance) {
  const std::vector<std::pair<uint8_t, GnssFixStatus>> qualities = {
      {0, GnssFixStatus::kNoFix},  {1, GnssFixStatus::kSingle},   {2, GnssFixStatus::kDgnss},
      {3, GnssFixStatus::kSingle}, {4, GnssFixStatus::kRtkFixed}, {5, GnssFixStatus::kRtkFloat},
      {6, GnssFixStatus::kNoFix},  {9, GnssFixStatus::kSbas}};
  ObjectList objects;
  for (size_t i = 0; i < qualities.size(); ++i) {
    GgaSpec spec;
    spec.quality = qualities[i].first;
    spec.altitude_m = 10.0;
    spec.undulation_m = 50.0;
    spec.hdop = 2.0f;
    objects.push_back(ggaObservation("gps", kT0 + i, spec));
  }
  GgaSpec no_hdop;
  no_hdop.hdop = 0.0f;
  objects.push_back(ggaObservation("gps", kT0 + 100, no_hdop));
  const auto messages = readWritten("gga.rawlog", objects);
  ASSERT_EQ(messages.size(), objects.size());
  for (size_t i = 0; i < qualities.size(); ++i) {
    const auto& fix = std::get<GnssFix>(messages[i].payload);
    EXPECT_EQ(fix.status, qualities[i].second) << "GGA quality " << int(qualities[i].first);
    EXPECT_DOUBLE_EQ(fix.height_m, 60.0);  // altitude above the geoid + undulation
  }
  const auto& rtk_float = std::get<GnssFix>(messages[5].payload);  // 2 x 4 m, vertical x 4
  ASSERT_TRUE(rtk_float.covariance_known);
  const Eigen::Matrix3d expected_m2 = Eigen::Vector3d(64, 64, 1024).asDiagonal();
  EXPECT_TRUE(rtk_float.covariance_enu_m2.isApprox(expected_m2));
  const auto& rtk_fixed = std::get<GnssFix>(messages[4].payload);  // 2 x 2 cm
  EXPECT_NEAR(rtk_fixed.covariance_enu_m2(0, 0), 0.04 * 0.04, 1e-12);
  EXPECT_FALSE(std::get<GnssFix>(messages[6].payload).covariance_known);      // dead reckoning
  EXPECT_FALSE(std::get<GnssFix>(messages.back().payload).covariance_known);  // HDOP 0
}

TEST(RawlogSourceWritten, RmcVelocityToEastNorthUp) {
  auto east = ggaObservation("gps", kT0, {});
  addRmc(*east, 10.0, 90.0, 'A');
  auto south = ggaObservation("gps", kT0 + 1, {});
  addRmc(*south, 10.0, 180.0, 'A');
  auto invalid = ggaObservation("gps", kT0 + 2, {});
  addRmc(*invalid, 10.0, 0.0, 'V');
  InputStats stats;
  const auto messages = readWritten("rmc.rawlog", {east, south, invalid}, &stats);
  std::vector<Eigen::Vector3d> velocities;
  for (const auto& message : messages) {
    if (const auto* velocity = std::get_if<GnssVelocity>(&message.payload)) {
      EXPECT_EQ(message.stream, "gps/velocity");
      velocities.push_back(velocity->velocity_enu_mps);
    }
  }
  ASSERT_EQ(velocities.size(), 2u);
  const double speed_mps = 10.0 * 1852.0 / 3600.0;
  EXPECT_LT((velocities[0] - Eigen::Vector3d(speed_mps, 0, 0)).norm(), 1e-9);
  EXPECT_LT((velocities[1] - Eigen::Vector3d(0, -speed_mps, 0)).norm(), 1e-9);
  EXPECT_EQ(stats.skipped("gps/velocity", "invalid_rmc"), 1u);
  EXPECT_EQ(stats.accepted("gps"), 3u);
}

TEST(RawlogSourceWritten, BadObservationsAreCountedByReason) {
  const Eigen::Vector3d g(0, 0, 9.8), zero(0, 0, 0);
  auto no_gyro = std::make_shared<mrpt::obs::CObservationIMU>();
  no_gyro->sensorLabel = "imu";
  no_gyro->timestamp = mrpt::Clock::fromDouble(kT0 + 0.3);
  no_gyro->set(mrpt::obs::IMU_X_ACC, 0.0);
  auto no_stamp = imuObservation("imu", kT0, g, zero);
  no_stamp->timestamp = INVALID_TIMESTAMP;
  auto binary_only = std::make_shared<mrpt::obs::CObservationGPS>();
  binary_only->sensorLabel = "gps";
  binary_only->timestamp = mrpt::Clock::fromDouble(kT0);
  auto odometry = std::make_shared<mrpt::obs::CObservationOdometry>();
  odometry->sensorLabel = "odometry";
  odometry->timestamp = mrpt::Clock::fromDouble(kT0);
  GgaSpec nan_latitude;
  nan_latitude.latitude_deg = std::nan("");
  InputStats stats;
  const auto messages = readWritten(
      "bad.rawlog",
      {imuObservation("imu", kT0 + 0.1, g, zero),
       imuObservation("imu", kT0 + 0.2, {std::nan(""), 0, 9.8}, zero), no_gyro, no_stamp,
       imuObservation("imu", kT0 + 0.1, g, zero), binary_only, odometry,
       ggaObservation("gps", kT0 + 0.4, nan_latitude), imuObservation("imu", kT0 + 0.5, g, zero)},
      &stats);
  EXPECT_EQ(messages.size(), 2u);
  EXPECT_EQ(stats.accepted("imu"), 2u);
  EXPECT_EQ(stats.skipped("imu", "non_finite"), 1u);
  EXPECT_EQ(stats.skipped("imu", "missing_fields"), 1u);
  EXPECT_EQ(stats.skipped("imu", "invalid_stamp"), 1u);
  EXPECT_EQ(stats.skipped("imu", "duplicate_stamp"), 1u);
  EXPECT_EQ(stats.skipped("gps", "no_gga_or_rmc"), 1u);
  EXPECT_EQ(stats.skipped("gps", "non_finite"), 1u);
  EXPECT_EQ(stats.skipped("odometry", "unsupported_observation"), 1u);
  EXPECT_EQ(stats.totalSkipped(), 7u);
}

TEST(RawlogSourceWritten, MessagesComeOutInStampOrderWithinTheWindow) {
  const Eigen::Vector3d g(0, 0, 9.8), zero(0, 0, 0);
  InputStats stats;
  // Arrival order 1.0 0.8 1.2 2.0 2.6 1.1: the last one is older than what was already given
  // out (the default window is 0.5 s).
  const auto messages = readWritten(
      "order.rawlog",
      {imuObservation("a", kT0 + 1.0, g, zero), imuObservation("b", kT0 + 0.8, g, zero),
       imuObservation("a", kT0 + 1.2, g, zero), imuObservation("c", kT0 + 2.0, g, zero),
       imuObservation("d", kT0 + 2.6, g, zero), imuObservation("e", kT0 + 1.1, g, zero)},
      &stats);
  std::vector<double> stamps;
  for (const auto& message : messages) stamps.push_back(stampOf(message.payload) - kT0);
  ASSERT_EQ(stamps.size(), 5u);
  const std::vector<double> expected = {0.8, 1.0, 1.2, 2.0, 2.6};
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(stamps[i], expected[i], 1e-6);
  EXPECT_EQ(stats.skipped("e", "out_of_order"), 1u);
}

TEST(RawlogSourceWritten, ActionSensoryFramePairsAreRead) {
  ObjectList objects;
  for (int i = 0; i < 2; ++i) {
    auto actions = std::make_shared<mrpt::obs::CActionCollection>();
    mrpt::obs::CActionRobotMovement2D odometry;
    odometry.computeFromOdometry(mrpt::poses::CPose2D(0.1, 0, 0), {});
    actions->insert(odometry);
    auto frame = std::make_shared<mrpt::obs::CSensoryFrame>();
    frame->insert(imuObservation("imu", kT0 + i, {0, 0, 9.8}, {0, 0, 0}));
    frame->insert(ggaObservation("gps", kT0 + i + 0.5, {}));
    objects.push_back(actions);
    objects.push_back(frame);
  }
  InputStats stats;
  const auto messages = readWritten("pairs.rawlog", objects, &stats);
  EXPECT_EQ(messages.size(), 4u);
  EXPECT_EQ(stats.accepted("imu"), 2u);
  EXPECT_EQ(stats.accepted("gps"), 2u);
  EXPECT_EQ(stats.skipped("mrpt::obs::CActionRobotMovement2D", "unsupported_action"), 2u);
}

TEST(RawlogSourceWritten, UnreadableEntryEndsTheDataAndIsCounted) {
  const std::string path = tempPath("unreadable.rawlog");
  auto odometry = std::make_shared<mrpt::obs::CObservationOdometry>();
  odometry->timestamp = mrpt::Clock::fromDouble(kT0 + 2);
  writeRawlog(path, {ggaObservation("gps", kT0, {}), ggaObservation("gps", kT0 + 1, {}), odometry,
                     ggaObservation("gps", kT0 + 3, {})});
  // Rename the odometry class inside the (uncompressed) bytes: an unregistered class, which
  // MRPT cannot skip, in the middle of the file.
  std::string bytes = decompressedBytes(path);
  const size_t at = bytes.find("CObservationOdometry");
  ASSERT_NE(at, std::string::npos);
  bytes[at + std::string("CObservationOdometry").size() - 1] = 'X';
  writeBytes(path, bytes);
  RawlogSource source(path);
  SilencedCerr silenced;
  EXPECT_EQ(readAll(source).size(), 2u);
  EXPECT_EQ(source.stats().skipped("rawlog", "unreadable_entry"), 1u);
  EXPECT_EQ(source.stats().skipped("rawlog", "truncated"), 0u);
}

TEST(RawlogSourceWritten, VelodyneScansDecodeOrCountAsEmpty) {
  SKIP_WITHOUT(kVlp16Rawlog);
  auto real = readFirstVelodyneScan(kVlp16Rawlog);
  ASSERT_TRUE(real);
  auto no_packets = std::make_shared<mrpt::obs::CObservationVelodyneScan>(*real);
  no_packets->scan_packets.clear();
  no_packets->timestamp = mrpt::Clock::fromDouble(mrpt::Clock::toDouble(real->timestamp) + 0.1);
  InputStats stats;
  const auto messages = readWritten("velodyne.rawlog", {real, no_packets}, &stats);
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_EQ(std::get<std::shared_ptr<const LidarScan>>(messages[0].payload)->points.size(), 11305u);
  EXPECT_EQ(stats.skipped("Velodyne1_SCAN", "empty_scan"), 1u);
}

TEST(RawlogSourceBadFile, CalibrationOfAnotherModelIsAConfigurationError) {
  SKIP_WITHOUT(kVlp16Rawlog);
  RawlogSourceOptions options;
  options.velodyne_calibration = "HDL32";
  try {
    RawlogSource source(kVlp16Rawlog, options);
    readAll(source);
    FAIL() << "no exception";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(kVlp16Rawlog), std::string::npos) << message;
    EXPECT_NE(message.find("32 lasers"), std::string::npos) << message;
  }
}
