/** @brief RawlogSource on the Debian rawlogs and on bad, truncated and corrupt files. */
#include "rawlog_test_support.h"

#include <gtest/gtest.h>

using namespace ins_ndt_fdie;
using namespace ins_ndt_fdie::rawlog_test;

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

// RawlogSource on bad files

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

// Truncated and corrupt copies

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
