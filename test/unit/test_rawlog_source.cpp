/** @brief RawlogSource and the Velodyne decoder on MRPT's Debian rawlogs and on written ones. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/rawlog_source.h>
#include <mrpt/core/Clock.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/obs/CObservationIMU.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationVelodyneScan.h>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

#include <velodyne_decoding.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

using namespace ins_ndt_fdie;
namespace fs = std::filesystem;

namespace {

const std::string kVlp16Rawlog = "/usr/share/mrpt/datasets/test_velodyne_VLP16.rawlog";
const std::string kRtkRawlog = "/usr/share/mrpt/datasets/test_rtk_path.rawlog";
const std::string kVlp16Xml =
    "/usr/share/mrpt/config_files/rawlog-grabber/velodyne_default_calib_VLP-16.xml";
constexpr double kEarthRadiusM = 6378137.0;
constexpr double kDeg = M_PI / 180.0;

#define SKIP_WITHOUT(path)                                                       \
  if (!fs::exists(path)) {                                                       \
    GTEST_SKIP() << "Debian file " << (path) << " absent (package mrpt-common)"; \
  }

std::string tempPath(const std::string& name) { return ::testing::TempDir() + "/rawlog_" + name; }

/** Keeps MRPT's own report of a bad entry (printed to std::cerr) out of the test log. */
class SilencedCerr {
 public:
  SilencedCerr() : previous_(std::cerr.rdbuf(sink_.rdbuf())) {}
  ~SilencedCerr() { std::cerr.rdbuf(previous_); }

 private:
  std::ostringstream sink_;
  std::streambuf* previous_;
};

mrpt::obs::CObservationVelodyneScan::Ptr readFirstVelodyneScan(const std::string& path) {
  mrpt::io::CFileGZInputStream file(path);
  auto archive = mrpt::serialization::archiveFrom(file);
  mrpt::obs::CActionCollection::Ptr actions;
  mrpt::obs::CSensoryFrame::Ptr frame;
  mrpt::obs::CObservation::Ptr observation;
  size_t entry = 0;
  while (mrpt::obs::CRawlog::getActionObservationPairOrObservation(archive, actions, frame,
                                                                    observation, entry)) {
    if (auto scan = std::dynamic_pointer_cast<mrpt::obs::CObservationVelodyneScan>(observation)) {
      return scan;
    }
  }
  return nullptr;
}

std::vector<SensorMessage> readAll(RawlogSource& source) {
  std::vector<SensorMessage> messages;
  while (auto message = source.next()) messages.push_back(std::move(*message));
  return messages;
}

std::string constructionError(const std::string& path) {
  SilencedCerr silenced;
  try {
    RawlogSource source(path);
    readAll(source);
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "";
}

/** Clockwise azimuth (the Velodyne's direction of rotation) of a point [rad]. */
double clockwiseAzimuth(const LidarPoint& point) { return -std::atan2(point.y, point.x); }

std::map<uint16_t, std::vector<LidarPoint>> pointsByRing(const LidarScan& scan) {
  std::map<uint16_t, std::vector<LidarPoint>> rings;
  for (const auto& point : scan.points) rings[point.ring].push_back(point);
  return rings;
}

/** East/north of a fix relative to a reference, flat earth (the test areas are < 1 km). */
Eigen::Vector2d eastNorthM(const GnssFix& fix, const GnssFix& reference) {
  return {(fix.longitude_deg - reference.longitude_deg) * kDeg * kEarthRadiusM *
              std::cos(reference.latitude_deg * kDeg),
          (fix.latitude_deg - reference.latitude_deg) * kDeg * kEarthRadiusM};
}

std::map<std::string, std::vector<GnssFix>> fixesByStream(const std::vector<SensorMessage>& all) {
  std::map<std::string, std::vector<GnssFix>> fixes;
  for (const auto& message : all) {
    if (const auto* fix = std::get_if<GnssFix>(&message.payload)) {
      fixes[message.stream].push_back(*fix);
    }
  }
  return fixes;
}

}  // namespace

// ------------------------------------------------------------------------------------------
// Velodyne decoding on the real VLP-16 rotation
// ------------------------------------------------------------------------------------------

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
      const double turn = std::remainder(
          clockwiseAzimuth(points[i]) - clockwiseAzimuth(points[i - 1]), 2.0 * M_PI);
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

// ------------------------------------------------------------------------------------------
// RawlogSource on the Debian rawlogs
// ------------------------------------------------------------------------------------------

TEST(RawlogSourceDebian, VelodyneRawlogYieldsOneDecodedScan) {
  SKIP_WITHOUT(kVlp16Rawlog);
  RawlogSource source(kVlp16Rawlog);
  EXPECT_NEAR(source.timeSpan().first, 1519637061.085268, 1e-5);
  EXPECT_TRUE(std::isnan(source.timeSpan().second));
  const auto messages = readAll(source);
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_EQ(messages[0].stream, "Velodyne1_SCAN");
  const auto& scan = std::get<std::shared_ptr<const LidarScan>>(messages[0].payload);
  ASSERT_TRUE(scan);
  EXPECT_EQ(scan->points.size(), 11305u);
  EXPECT_EQ(source.stats().accepted("Velodyne1_SCAN"), 1u);
  EXPECT_EQ(source.stats().totalSkipped(), 0u);
}

TEST(RawlogSourceDebian, RtkPathCountsPerReceiverAndStream) {
  SKIP_WITHOUT(kRtkRawlog);
  RawlogSource source(kRtkRawlog);
  EXPECT_DOUBLE_EQ(source.timeSpan().first, 1226225355.0);  // 2008-11-09 10:09:15 UTC
  const auto messages = readAll(source);
  EXPECT_EQ(messages.size(), 1305u);
  const InputStats& stats = source.stats();
  // Front receivers at 5 Hz with GGA + RMC, the rear one at 1 Hz with GGA only.
  EXPECT_EQ(stats.accepted("GPS_RTK_FRONT_L"), 307u);
  EXPECT_EQ(stats.accepted("GPS_RTK_FRONT_R"), 307u);
  EXPECT_EQ(stats.accepted("GPS_RTK_REAR"), 77u);
  EXPECT_EQ(stats.accepted("GPS_RTK_FRONT_L/velocity"), 307u);
  EXPECT_EQ(stats.accepted("GPS_RTK_FRONT_R/velocity"), 307u);
  EXPECT_EQ(stats.accepted("GPS_RTK_REAR/velocity"), 0u);
  // The one skip: the comment entry at the start of the file.
  EXPECT_EQ(stats.totalSkipped(), 1u);
  EXPECT_EQ(stats.skipped("mrpt::obs::CObservationComment", "unsupported_observation"), 1u);
}

TEST(RawlogSourceDebian, RtkPathFixesAreValidNearbyAndOrdered) {
  SKIP_WITHOUT(kRtkRawlog);
  RawlogSource source(kRtkRawlog);
  const auto messages = readAll(source);
  ASSERT_FALSE(messages.empty());
  Time previous = -1.0;
  for (const auto& message : messages) {
    ASSERT_GE(stampOf(message.payload), previous);
    previous = stampOf(message.payload);
  }
  EXPECT_NEAR(previous, 1226225431.2, 1e-6);

  std::map<std::string, std::map<GnssFixStatus, size_t>> statuses;
  const auto fixes = fixesByStream(messages);
  const GnssFix& first = fixes.begin()->second.front();
  for (const auto& [stream, stream_fixes] : fixes) {
    for (const auto& fix : stream_fixes) {
      ++statuses[stream][fix.status];
      EXPECT_LT(eastNorthM(fix, first).norm(), 1000.0);
      EXPECT_GT(fix.height_m, 40.0);  // heights 46-52 m: the log has no geoid undulation
      EXPECT_LT(fix.height_m, 60.0);
      // RTK fixed: sigma = HDOP (0.99 .. 2.4) x 2 cm; float: x 4 m (the ROS driver's table).
      ASSERT_TRUE(fix.covariance_known);
      const double sigma_m = std::sqrt(fix.covariance_enu_m2(0, 0));
      const double per_hdop_m = fix.status == GnssFixStatus::kRtkFixed ? 0.02 : 4.0;
      EXPECT_GT(sigma_m, 0.9 * per_hdop_m);
      EXPECT_LT(sigma_m, 2.5 * per_hdop_m);
      EXPECT_NEAR(fix.covariance_enu_m2(2, 2), 16.0 * sigma_m * sigma_m, 1e-9);
    }
  }
  EXPECT_EQ(statuses["GPS_RTK_FRONT_L"][GnssFixStatus::kRtkFixed], 307u);
  EXPECT_EQ(statuses["GPS_RTK_FRONT_R"][GnssFixStatus::kRtkFixed], 299u);
  EXPECT_EQ(statuses["GPS_RTK_FRONT_R"][GnssFixStatus::kRtkFloat], 8u);
  EXPECT_EQ(statuses["GPS_RTK_REAR"][GnssFixStatus::kRtkFixed], 77u);
  // Surprise of this log: the 8 RTK float fixes of FRONT_R (t = 390.6 .. 392.4) repeat one
  // position while the vehicle moves on at 4 m/s: a frozen receiver output, not a fix.
  std::set<std::pair<double, double>> float_positions;
  for (const auto& fix : fixes.at("GPS_RTK_FRONT_R")) {
    if (fix.status == GnssFixStatus::kRtkFloat) {
      float_positions.insert({fix.latitude_deg, fix.longitude_deg});
    }
  }
  EXPECT_EQ(float_positions.size(), 1u);
}

TEST(RawlogSourceDebian, RtkPathReceiverGeometry) {
  SKIP_WITHOUT(kRtkRawlog);
  RawlogSource source(kRtkRawlog);
  auto fixes = fixesByStream(readAll(source));
  std::map<Time, GnssFix> right_by_time;
  for (const auto& fix : fixes["GPS_RTK_FRONT_R"]) right_by_time[fix.t] = fix;
  // The two front antennas are a fixed baseline apart (median 1.15 m).
  std::vector<double> baselines_m;
  for (const auto& fix : fixes["GPS_RTK_FRONT_L"]) {
    const auto right = right_by_time.find(fix.t);
    if (right != right_by_time.end()) baselines_m.push_back(eastNorthM(fix, right->second).norm());
  }
  ASSERT_GT(baselines_m.size(), 250u);  // 276 stamps are shared by the two
  std::nth_element(baselines_m.begin(), baselines_m.begin() + baselines_m.size() / 2,
                   baselines_m.end());
  EXPECT_NEAR(baselines_m[baselines_m.size() / 2], 1.15, 0.1);
  // Surprise of this log: the rear receiver sits a constant (147 m W, 29 m N) from the front
  // pair, i.e. its RTK solution has another base position. Do not fuse it with them.
  for (const auto& fix : fixes["GPS_RTK_REAR"]) {
    const auto right = right_by_time.find(fix.t);
    if (right == right_by_time.end()) continue;
    const Eigen::Vector2d offset = eastNorthM(fix, right->second);
    EXPECT_NEAR(offset.x(), -146.9, 0.5);
    EXPECT_NEAR(offset.y(), 29.0, 0.5);
  }
}

TEST(RawlogSourceDebian, RtkPathVelocityAgreesWithPositionChange) {
  SKIP_WITHOUT(kRtkRawlog);
  RawlogSource source(kRtkRawlog);
  const auto messages = readAll(source);
  std::vector<GnssFix> fixes;
  std::map<Time, Eigen::Vector3d> velocity_by_time;
  for (const auto& message : messages) {
    if (message.stream == "GPS_RTK_FRONT_R") fixes.push_back(std::get<GnssFix>(message.payload));
    if (message.stream == "GPS_RTK_FRONT_R/velocity") {
      const auto& velocity = std::get<GnssVelocity>(message.payload);
      velocity_by_time[velocity.t] = velocity.velocity_enu_mps;
      EXPECT_FALSE(velocity.covariance_known);
      EXPECT_EQ(velocity.velocity_enu_mps.z(), 0.0);  // RMC has no vertical speed
    }
  }
  size_t compared = 0;
  for (size_t i = 0; i + 5 < fixes.size(); i += 5) {
    const GnssFix& a = fixes[i];
    const GnssFix& b = fixes[i + 5];
    // The RTK float stretch is a frozen repeat of one fix (see RtkPathFixesAre...).
    if (a.status != GnssFixStatus::kRtkFixed || b.status != GnssFixStatus::kRtkFixed) continue;
    const Eigen::Vector2d mean_velocity = eastNorthM(b, a) / (b.t - a.t);
    const Eigen::Vector3d reported = velocity_by_time.at(a.t);
    EXPECT_LT((mean_velocity - reported.head<2>()).norm(), 0.6) << "at t=" << a.t;
    ++compared;
  }
  EXPECT_GT(compared, 50u);
}

// ------------------------------------------------------------------------------------------
// RawlogSource on bad files
// ------------------------------------------------------------------------------------------

TEST(RawlogSourceBadFile, MissingFileThrowsNamingThePath) {
  const std::string path = "/nonexistent/dir/no_such.rawlog";
  const std::string error = constructionError(path);
  EXPECT_NE(error.find(path), std::string::npos) << error;
}

TEST(RawlogSourceBadFile, EmptyFileThrowsNamingThePath) {
  const std::string path = tempPath("empty.rawlog");
  std::ofstream(path, std::ios::trunc).close();
  const std::string error = constructionError(path);
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("empty"), std::string::npos) << error;
}

TEST(RawlogSourceBadFile, TextFileThrowsNamingThePath) {
  const std::string path = tempPath("text.rawlog");
  std::ofstream(path) << "this is not an MRPT rawlog\n";
  const std::string error = constructionError(path);
  EXPECT_NE(error.find(path), std::string::npos) << error;
}

TEST(RawlogSourceBadFile, BadCalibrationOptionThrows) {
  SKIP_WITHOUT(kRtkRawlog);
  RawlogSourceOptions options;
  options.velodyne_calibration = "VLP99";
  EXPECT_THROW(RawlogSource(kRtkRawlog, options), std::runtime_error);
}

// ------------------------------------------------------------------------------------------
// Truncated and corrupt copies
// ------------------------------------------------------------------------------------------

namespace {

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), bytes.size());
}

/** The uncompressed content of a (gzip) rawlog. */
std::string decompressedBytes(const std::string& path) {
  mrpt::io::CFileGZInputStream in(path);
  std::string bytes;
  char buffer[4096];
  size_t count = 0;
  while ((count = in.Read(buffer, sizeof(buffer))) > 0 && count <= sizeof(buffer)) {
    bytes.append(buffer, count);
  }
  return bytes;
}

/** Reads a cut copy; returns the number of messages, or -1 if the constructor refused it. */
int messagesOfCutCopy(const std::string& bytes, size_t length, const std::string& name,
                      size_t* truncated_count = nullptr) {
  const std::string path = tempPath(name);
  writeBytes(path, bytes.substr(0, length));
  SilencedCerr silenced;
  try {
    RawlogSource source(path);
    const int count = static_cast<int>(readAll(source).size());
    if (truncated_count) *truncated_count = source.stats().skipped("rawlog", "truncated");
    return count;
  } catch (const std::runtime_error&) {
    return -1;
  }
}

}  // namespace

TEST(RawlogSourceBadFile, TruncatedCompressedCopiesEndCleanly) {
  SKIP_WITHOUT(kRtkRawlog);
  const std::string bytes = readBytes(kRtkRawlog);
  int previous = 0;
  for (double fraction : {0.2, 0.5, 0.8, 0.97}) {
    size_t truncated = 0;
    const int count = messagesOfCutCopy(bytes, static_cast<size_t>(fraction * bytes.size()),
                                        "cut_compressed.rawlog", &truncated);
    EXPECT_GT(count, previous) << "fraction " << fraction;
    EXPECT_LT(count, 1305) << "fraction " << fraction;
    EXPECT_EQ(truncated, 1u) << "fraction " << fraction;
    previous = count;
  }
}

TEST(RawlogSourceBadFile, TruncatedPlainCopiesEndCleanlyAtEveryCut) {
  SKIP_WITHOUT(kRtkRawlog);
  const std::string bytes = decompressedBytes(kRtkRawlog);
  ASSERT_EQ(bytes.size(), 200627u);
  EXPECT_EQ(messagesOfCutCopy(bytes, bytes.size(), "cut_plain.rawlog"), 1305);
  int previous = -1;
  for (size_t length = 1; length < bytes.size(); length += 1201) {
    size_t truncated = 0;
    const int count = messagesOfCutCopy(bytes, length, "cut_plain.rawlog", &truncated);
    ASSERT_GE(count, previous) << "cut at " << length;  // never more lost by reading more
    ASSERT_LT(count, 1305) << "cut at " << length;
    if (count >= 0) {
      EXPECT_LE(truncated, 1u);
    }
    previous = count;
  }
  EXPECT_GT(previous, 1200);
}

TEST(RawlogSourceBadFile, TruncatedVelodyneCopyThrowsNamingThePath) {
  SKIP_WITHOUT(kVlp16Rawlog);
  const std::string path = tempPath("cut_velodyne.rawlog");
  const std::string bytes = decompressedBytes(kVlp16Rawlog);
  writeBytes(path, bytes.substr(0, bytes.size() / 2));  // its only entry is cut
  const std::string error = constructionError(path);
  EXPECT_NE(error.find(path), std::string::npos) << error;
}

// ------------------------------------------------------------------------------------------
// Written rawlogs with known content
// ------------------------------------------------------------------------------------------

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
  EXPECT_FALSE(std::get<GnssFix>(messages[6].payload).covariance_known);  // dead reckoning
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
  writeRawlog(path, {ggaObservation("gps", kT0, {}), ggaObservation("gps", kT0 + 1, {}),
                     odometry, ggaObservation("gps", kT0 + 3, {})});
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
  EXPECT_EQ(std::get<std::shared_ptr<const LidarScan>>(messages[0].payload)->points.size(),
            11305u);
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
