/**
 * @brief The length check of serialized rawlog objects (rawlog_object_check.h): it walks every
 * entry of the Debian rawlogs to the length MRPT reads, and finds corrupt lengths of strings,
 * vectors and counts before MRPT sizes anything from them.
 */
#include "rawlog_test_support.h"

#include <rawlog_lookahead_stream.h>
#include <rawlog_object_check.h>

#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/obs/CObservationComment.h>

#include <gtest/gtest.h>

#include <cstring>

using namespace ins_ndt_fdie;
using namespace ins_ndt_fdie::rawlog_test;
using Status = RawlogObjectCheck::Status;

namespace {

/** Entries of a rawlog walked by the check, then read by MRPT from the same stream. */
struct WalkResult {
  size_t entries = 0;
  size_t verified = 0;
  size_t length_mismatches = 0;
};

WalkResult walkThenRead(const std::string& path) {
  RawlogLookaheadStream stream;
  std::string error;
  EXPECT_TRUE(stream.open(path, error)) << error;
  auto archive = mrpt::serialization::archiveFrom(stream);
  WalkResult result;
  while (!stream.atEnd()) {
    const RawlogObjectCheck check = checkNextRawlogObject(stream);
    EXPECT_NE(check.status, Status::kCorruptLength) << check.detail;
    const uint64_t before = stream.getPosition();
    archive.ReadObject();
    ++result.entries;
    if (check.status != Status::kVerified) continue;
    ++result.verified;
    if (check.bytes != stream.getPosition() - before) ++result.length_mismatches;
  }
  return result;
}

std::string writePlain(const std::string& name,
                       const std::vector<mrpt::serialization::CSerializable::Ptr>& objects) {
  const std::string path = tempPath(name);
  mrpt::io::CFileOutputStream out(path);
  auto archive = mrpt::serialization::archiveFrom(out);
  for (const auto& object : objects) archive << *object;
  return path;
}

mrpt::obs::CObservationGPS::Ptr gpsWithGga(double t) {
  auto gps = std::make_shared<mrpt::obs::CObservationGPS>();
  gps->sensorLabel = "GPS";
  gps->timestamp = mrpt::Clock::fromDouble(t);
  mrpt::obs::gnss::Message_NMEA_GGA gga;
  gga.fields.latitude_degrees = 36.7;
  gga.fields.longitude_degrees = -4.5;
  gga.fields.fix_quality = 4;
  gga.fields.HDOP = 1.0f;
  gps->setMsg(gga);
  return gps;
}

}  // namespace

// Every entry of MRPT's own rawlogs: the walk ends where MRPT's read ends.

class RawlogObjectCheckDebian : public ::testing::TestWithParam<std::string> {};

TEST_P(RawlogObjectCheckDebian, WalksEveryEntryToTheLengthMrptReads) {
  std::string path = GetParam();
  SKIP_WITHOUT(path);
  if (path == kRtkRawlog) {  // the plain copy: the file-size path of the look-ahead stream
    const std::string plain = tempPath("rtk_plain.rawlog");
    writeBytes(plain, decompressedBytes(kRtkRawlog));
    const WalkResult plain_result = walkThenRead(plain);
    EXPECT_EQ(plain_result.entries, 692u);  // a comment and 691 GPS observations
    EXPECT_EQ(plain_result.verified, plain_result.entries);
    EXPECT_EQ(plain_result.length_mismatches, 0u);
  }
  const WalkResult result = walkThenRead(path);
  EXPECT_GT(result.entries, 0u);
  EXPECT_EQ(result.verified, result.entries);
  EXPECT_EQ(result.length_mismatches, 0u);
}

INSTANTIATE_TEST_SUITE_P(Rawlogs, RawlogObjectCheckDebian,
                         ::testing::Values(kRtkRawlog, kVlp16Rawlog));

// Written objects of every modelled class: verified, with MRPT's length.

TEST(RawlogObjectCheck, WrittenObjectsOfEveryModelledClassAreVerified) {
  using namespace mrpt::obs;
  auto comment = std::make_shared<CObservationComment>();
  comment->text = "a comment";
  auto imu = std::make_shared<CObservationIMU>();
  imu->sensorLabel = "IMU";
  imu->set(IMU_X_ACC, 1.0);
  auto gps = gpsWithGga(1.0);
  gnss::Message_TOPCON_SATS sats;
  sats.USIs = {1, 2, 3};
  sats.ELs = {10, 20, 30};
  sats.AZs = {100, 200, 300};
  gps->setMsg(sats);
  gnss::Message_NMEA_RMC rmc;
  gps->setMsg(rmc);
  gnss::Message_TOPCON_PZS pzs;
  gps->setMsg(pzs);
  auto frame = std::make_shared<CSensoryFrame>();
  frame->insert(std::make_shared<CObservationIMU>(*imu));
  frame->insert(gpsWithGga(2.0));
  auto velodyne = fs::exists(kVlp16Rawlog) ? readFirstVelodyneScan(kVlp16Rawlog) : nullptr;
  std::vector<mrpt::serialization::CSerializable::Ptr> objects = {comment, imu, gps, frame};
  if (velodyne) objects.push_back(velodyne);
  const WalkResult result = walkThenRead(writePlain("every_class.rawlog", objects));
  EXPECT_EQ(result.entries, objects.size());
  EXPECT_EQ(result.verified, objects.size());
  EXPECT_EQ(result.length_mismatches, 0u);
}

// Corrupt lengths: one object written by MRPT with one length field patched.

struct CorruptionCase {
  std::string name;
  std::string field;  ///< expected in the check's detail
};

class RawlogObjectCheckCorrupt : public ::testing::TestWithParam<CorruptionCase> {};

/** The object of a case and the bytes that follow the length field to patch. */
std::pair<mrpt::serialization::CSerializable::Ptr, std::string> corruptionTarget(
    const std::string& name) {
  using namespace mrpt::obs;
  const std::string marker(7, '\xA5');
  if (name == "imu_sensor_label") {
    auto imu = std::make_shared<CObservationIMU>();
    imu->sensorLabel = marker;
    return {imu, marker};
  }
  if (name == "gps_topcon_sats") {
    auto gps = gpsWithGga(1.0);
    gnss::Message_TOPCON_SATS sats;
    sats.USIs.assign(marker.begin(), marker.end());
    gps->setMsg(sats);
    return {gps, marker};
  }
  if (name == "comment_text") {
    auto comment = std::make_shared<CObservationComment>();
    comment->text = marker;
    return {comment, marker};
  }
  // sensory_frame_count: the frame's observation count, followed by its first object's header.
  auto frame = std::make_shared<CSensoryFrame>();
  frame->insert(std::make_shared<CObservationIMU>());
  const std::string class_name = "mrpt::obs::CObservationIMU";
  return {frame, std::string(1, static_cast<char>(0x80 | class_name.size())) + class_name};
}

TEST_P(RawlogObjectCheckCorrupt, LengthBeyondTheFileIsFoundAndEndsTheReading) {
  const auto& [name, field] = GetParam();
  const auto [object, follows_length] = corruptionTarget(name);
  const std::string path = writePlain("corrupt_" + name + ".rawlog", {gpsWithGga(0.5), object});
  std::string bytes = readBytes(path);
  const size_t at = bytes.rfind(follows_length);
  ASSERT_NE(at, std::string::npos);
  ASSERT_GE(at, 4u);
  const uint32_t corrupt = 0x7FFFFFF0u;  // MRPT would allocate 2 GB for it
  std::memcpy(&bytes[at - 4], &corrupt, sizeof(corrupt));
  writeBytes(path, bytes);

  RawlogLookaheadStream stream;
  std::string error;
  ASSERT_TRUE(stream.open(path, error)) << error;
  auto archive = mrpt::serialization::archiveFrom(stream);
  EXPECT_EQ(checkNextRawlogObject(stream).status, Status::kVerified);
  archive.ReadObject();  // the good fix before
  const RawlogObjectCheck check = checkNextRawlogObject(stream);
  EXPECT_EQ(check.status, Status::kCorruptLength);
  EXPECT_NE(check.detail.find(field), std::string::npos) << check.detail;

  SilencedCerr silenced;
  RawlogSource source(path);
  EXPECT_EQ(readAll(source).size(), 1u);  // the fix before the damaged entry
  EXPECT_EQ(source.stats().skipped("rawlog", "truncated"), 1u);
  EXPECT_EQ(source.stats().totalSkipped(), 1u);
}

INSTANTIATE_TEST_SUITE_P(
    Fields, RawlogObjectCheckCorrupt,
    ::testing::Values(CorruptionCase{"imu_sensor_label", "CObservationIMU.sensorLabel"},
                      CorruptionCase{"gps_topcon_sats", "CObservationGPS.USIs"},
                      CorruptionCase{"comment_text", "CObservationComment.text"},
                      CorruptionCase{"sensory_frame_count", "CSensoryFrame.observations"}),
    [](const auto& info) { return info.param.name; });

// The input fuzzing found (fuzz round 2): the ELs length of a TOPCON_SATS message in the 5th
// GPS entry claims 2285891584 bytes of a 7237-byte file (MRPT allocated them: 6.8 GB peak RSS).

TEST(RawlogObjectCheck, FuzzFoundTopconSatsLengthEndsTheReadingAfterTheFourGoodFixes) {
  const std::string path =
      std::string(INS_NDT_FDIE_SOURCE_DIR) + "/fuzz/regressions/rawlog/gnss_topcon_sats_length_oom";
  RawlogLookaheadStream stream;
  std::string error;
  ASSERT_TRUE(stream.open(path, error)) << error;
  auto archive = mrpt::serialization::archiveFrom(stream);
  for (int entry = 0; entry < 5; ++entry) {  // the comment and four GPS entries
    EXPECT_EQ(checkNextRawlogObject(stream).status, Status::kVerified) << "entry " << entry;
    archive.ReadObject();
  }
  EXPECT_EQ(stream.getPosition(), 3023u);
  const RawlogObjectCheck check = checkNextRawlogObject(stream);
  EXPECT_EQ(check.status, Status::kCorruptLength);
  EXPECT_EQ(check.detail, "CObservationGPS.ELs: 2285891584 x 1 bytes, beyond the end of the file");

  SilencedCerr silenced;
  RawlogSource source(path);
  size_t fixes = 0;
  for (const auto& message : readAll(source))
    fixes += std::holds_alternative<GnssFix>(message.payload);
  EXPECT_EQ(fixes, 4u);
  EXPECT_EQ(source.stats().skipped("rawlog", "truncated"), 1u);
}
