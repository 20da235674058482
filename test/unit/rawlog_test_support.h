/** @brief Shared fixtures of the rawlog and Velodyne tests: Debian files, readers, geometry. */
#pragma once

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

namespace ins_ndt_fdie::rawlog_test {

namespace fs = std::filesystem;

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

inline std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "/rawlog_" + name;
}

/** Keeps MRPT's own report of a bad entry (printed to std::cerr) out of the test log. */
class SilencedCerr {
 public:
  SilencedCerr() : previous_(std::cerr.rdbuf(sink_.rdbuf())) {}
  ~SilencedCerr() { std::cerr.rdbuf(previous_); }

 private:
  std::ostringstream sink_;
  std::streambuf* previous_;
};

inline mrpt::obs::CObservationVelodyneScan::Ptr readFirstVelodyneScan(const std::string& path) {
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

inline std::vector<SensorMessage> readAll(RawlogSource& source) {
  std::vector<SensorMessage> messages;
  while (auto message = source.next()) messages.push_back(std::move(*message));
  return messages;
}

inline std::string constructionError(const std::string& path) {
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
inline double clockwiseAzimuth(const LidarPoint& point) { return -std::atan2(point.y, point.x); }

inline std::map<uint16_t, std::vector<LidarPoint>> pointsByRing(const LidarScan& scan) {
  std::map<uint16_t, std::vector<LidarPoint>> rings;
  for (const auto& point : scan.points) rings[point.ring].push_back(point);
  return rings;
}

/** East/north of a fix relative to a reference, flat earth (the test areas are < 1 km). */
inline Eigen::Vector2d eastNorthM(const GnssFix& fix, const GnssFix& reference) {
  return {(fix.longitude_deg - reference.longitude_deg) * kDeg * kEarthRadiusM *
              std::cos(reference.latitude_deg * kDeg),
          (fix.latitude_deg - reference.latitude_deg) * kDeg * kEarthRadiusM};
}

inline std::map<std::string, std::vector<GnssFix>> fixesByStream(
    const std::vector<SensorMessage>& all) {
  std::map<std::string, std::vector<GnssFix>> fixes;
  for (const auto& message : all) {
    if (const auto* fix = std::get_if<GnssFix>(&message.payload)) {
      fixes[message.stream].push_back(*fix);
    }
  }
  return fixes;
}

inline std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), bytes.size());
}

/** The uncompressed content of a (gzip) rawlog. */
inline std::string decompressedBytes(const std::string& path) {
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
inline int messagesOfCutCopy(const std::string& bytes, size_t length, const std::string& name,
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

}  // namespace ins_ndt_fdie::rawlog_test
