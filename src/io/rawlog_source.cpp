/** @brief MRPT rawlog reader: IMU, NMEA GGA/RMC and Velodyne observations -> SensorMessages. */
#include <ins_ndt_fdie/rawlog_source.h>

#include "rawlog_conversions.h"
#include "rawlog_lookahead_stream.h"
#include "rawlog_object_check.h"
#include "velodyne_decoding.h"

#include <mrpt/core/Clock.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/obs/CObservationIMU.h>
#include <mrpt/obs/CObservationVelodyneScan.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <stdexcept>

namespace ins_ndt_fdie {
namespace {

using mrpt::obs::CObservationGPS;
using mrpt::obs::CObservationIMU;
using mrpt::obs::CObservationVelodyneScan;
using rawlog_conversions::fixFromGga;
using rawlog_conversions::hasAccelerationAndRate;
using rawlog_conversions::imuSampleOf;
using rawlog_conversions::velocityFromRmc;

const char* const kFileStream = "rawlog";  ///< stream of file-level skips (cut-off entry, ...)
/** An entry that runs past the end of the file: cut off, or a length field beyond the end. */
const char* const kTruncated = "truncated";
/** GGA and RMC of one receiver share its stamps: separate streams, or the stamp check of the
 *  TimeOrderingBuffer would drop one of the two as a duplicate. */
const char* const kVelocityStreamSuffix = "/velocity";

/** The stream of an observation: its sensorLabel, or its class name when it has none. */
std::string streamOf(const mrpt::obs::CObservation& observation) {
  return observation.sensorLabel.empty() ? observation.GetRuntimeClass()->className
                                         : observation.sensorLabel;
}

/** The message of a class, or null (MRPT 2.5.8's const getMsgByClassPtr() does not compile). */
template <class Message>
const Message* messageOf(const CObservationGPS& gps) {
  const auto it =
      gps.messages.find(static_cast<mrpt::obs::gnss::gnss_message_type_t>(Message::msg_type));
  return it == gps.messages.end() ? nullptr : dynamic_cast<const Message*>(it->second.get());
}

}  // namespace

struct RawlogSource::Impl {
  Impl(const std::string& rawlog_path, const RawlogSourceOptions& source_options);
  void open();
  bool readEntry();
  bool lengthsFitInFile();
  void handleObject(const mrpt::serialization::CSerializable& object);
  void noteEndOfData(uint64_t position_before);
  void handleObservation(const mrpt::obs::CObservation& observation);
  void handleGps(const CObservationGPS& gps, const std::string& stream, Time t);
  void handleVelodyne(const CObservationVelodyneScan& velodyne, const std::string& stream);
  void push(std::string stream, SensorPayload payload);

  std::string path;
  RawlogSourceOptions options;
  mrpt::obs::VelodyneCalibration calibration;  ///< empty: each scan's embedded calibration
  RawlogLookaheadStream file;
  mrpt::serialization::CArchive::UniquePtr archive;
  InputStats stats;
  TimeOrderingBuffer buffer;
  size_t entries_read = 0;
  size_t messages_pushed = 0;
  bool end_of_data = false;
  Time first_stamp = std::numeric_limits<double>::quiet_NaN();
};

RawlogSource::Impl::Impl(const std::string& rawlog_path, const RawlogSourceOptions& source_options)
    : path(rawlog_path),
      options(source_options),
      buffer(source_options.reorder_window_s, &stats, source_options.max_stamp_jump_s) {
  try {
    calibration = loadVelodyneCalibration(options.velodyne_calibration);
  } catch (const VelodyneCalibrationError& error) {
    throw std::runtime_error("RawlogSource '" + path + "': " + error.what());
  }
  open();
}

void RawlogSource::Impl::open() {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw std::runtime_error("RawlogSource: no such rawlog file: '" + path + "'");
  }
  if (std::filesystem::file_size(path, error) == 0) {
    throw std::runtime_error("RawlogSource: rawlog file is empty: '" + path + "'");
  }
  std::string open_error;
  if (!file.open(path, open_error)) {
    throw std::runtime_error("RawlogSource: cannot open '" + path + "': " + open_error);
  }
  archive = mrpt::serialization::archiveUniquePtrFrom(file);
  // Read up to the first message: this validates the file and gives timeSpan() its start.
  while (messages_pushed == 0 && readEntry()) {
  }
  if (entries_read == 0) {
    throw std::runtime_error("RawlogSource: '" + path +
                             "' is not a readable MRPT rawlog (its first entry cannot be read)");
  }
}

/**
 * Reads one rawlog entry: an observation, a sensory frame of observations or an action
 * collection (of the action/sensory-frame format), once its length fields fit in the file.
 */
bool RawlogSource::Impl::readEntry() {
  if (end_of_data) return false;
  if (!lengthsFitInFile()) return false;
  const uint64_t position_before = file.getPosition();
  mrpt::serialization::CSerializable::Ptr object;
  try {
    object = archive->ReadObject();
  } catch (const std::exception&) {
    noteEndOfData(position_before);
    return false;
  }
  ++entries_read;
  if (object) handleObject(*object);
  return true;
}

/**
 * MRPT sizes strings and vectors from the length it reads before it reads their bytes: an entry
 * with a corrupt length would cost gigabytes. An entry whose length field reaches past the end
 * of the file (a cut-off file, or a corrupt length: the log line gives the field and its value)
 * is a truncated entry; it ends the reading (MRPT's entries have no framing to find the next
 * one after it).
 */
bool RawlogSource::Impl::lengthsFitInFile() {
  const RawlogObjectCheck check = checkNextRawlogObject(file);
  if (check.status != RawlogObjectCheck::Status::kCorruptLength) return true;
  end_of_data = true;
  stats.countSkip(kFileStream, kTruncated);
  std::cerr << "RawlogSource '" << path << "': the entry at byte " << file.getPosition()
            << " is damaged (" << check.detail << "); reading stops there\n";
  return false;
}

void RawlogSource::Impl::handleObject(const mrpt::serialization::CSerializable& object) {
  if (const auto* observation = dynamic_cast<const mrpt::obs::CObservation*>(&object)) {
    handleObservation(*observation);
  } else if (const auto* frame = dynamic_cast<const mrpt::obs::CSensoryFrame*>(&object)) {
    for (const auto& frame_observation : *frame) {
      if (frame_observation) handleObservation(*frame_observation);
    }
  } else if (const auto* actions = dynamic_cast<const mrpt::obs::CActionCollection*>(&object)) {
    for (const auto& action : *actions) {
      stats.countSkip(action->GetRuntimeClass()->className, "unsupported_action");
    }
  } else {
    stats.countSkip(object.GetRuntimeClass()->className, "unsupported_object");
  }
}

/**
 * MRPT answers `false` alike at the end of data, on an entry cut off by the end of the file and
 * on one it cannot deserialize (an unregistered class, garbage): tell them apart by whether the
 * failed read consumed bytes and whether it reached the end of the file.
 */
void RawlogSource::Impl::noteEndOfData(uint64_t position_before) {
  end_of_data = true;
  const bool consumed = file.getPosition() != position_before;
  const bool at_end = file.atEnd();
  if (!consumed && at_end) return;  // a clean end between two entries
  stats.countSkip(kFileStream, at_end ? kTruncated : "unreadable_entry");
}

void RawlogSource::Impl::handleObservation(const mrpt::obs::CObservation& observation) {
  const std::string stream = streamOf(observation);
  const auto* imu = dynamic_cast<const CObservationIMU*>(&observation);
  const auto* gps = dynamic_cast<const CObservationGPS*>(&observation);
  const auto* velodyne = dynamic_cast<const CObservationVelodyneScan*>(&observation);
  if (imu == nullptr && gps == nullptr && velodyne == nullptr) {
    stats.countSkip(stream, "unsupported_observation");
    return;
  }
  if (observation.timestamp == INVALID_TIMESTAMP) {
    stats.countSkip(stream, "invalid_stamp");
    return;
  }
  const Time t = mrpt::Clock::toDouble(observation.timestamp);
  if (imu != nullptr) {
    if (!hasAccelerationAndRate(*imu)) {
      stats.countSkip(stream, "missing_fields");
      return;
    }
    push(stream, imuSampleOf(*imu, t));
  } else if (gps != nullptr) {
    handleGps(*gps, stream, t);
  } else {
    handleVelodyne(*velodyne, stream);
  }
}

void RawlogSource::Impl::handleGps(const CObservationGPS& gps, const std::string& stream, Time t) {
  const auto* gga = messageOf<mrpt::obs::gnss::Message_NMEA_GGA>(gps);
  const auto* rmc = messageOf<mrpt::obs::gnss::Message_NMEA_RMC>(gps);
  if (gga == nullptr && rmc == nullptr) {
    stats.countSkip(stream, "no_gga_or_rmc");  // e.g. only Novatel/Topcon binary messages
    return;
  }
  if (gga != nullptr) push(stream, fixFromGga(gga->fields, t));
  if (rmc != nullptr) {
    const std::string velocity_stream = stream + kVelocityStreamSuffix;
    if (rmc->fields.validity_char != 'A') {
      stats.countSkip(velocity_stream, "invalid_rmc");
    } else {
      push(velocity_stream, velocityFromRmc(rmc->fields, t));
    }
  }
}

void RawlogSource::Impl::handleVelodyne(const CObservationVelodyneScan& velodyne,
                                        const std::string& stream) {
  VelodyneDecodeStats dropped;
  std::shared_ptr<LidarScan> scan;
  try {
    scan = std::make_shared<LidarScan>(decodeVelodyneScan(velodyne, calibration, {}, &dropped));
  } catch (const VelodyneCalibrationError& error) {
    // Every scan would fail the same way: a configuration error, not a bad scan.
    throw std::runtime_error("RawlogSource '" + path + "': " + error.what());
  } catch (const std::exception&) {
    stats.countSkip(stream, skip_reason::kUndecodableScan);
    return;
  }
  // Counted per point (the scan itself is kept): these reasons name points, not messages.
  if (dropped.non_finite_points)
    stats.countSkip(stream, skip_reason::kNonFinitePoint, dropped.non_finite_points);
  if (dropped.late_points) stats.countSkip(stream, skip_reason::kBadPointTime, dropped.late_points);
  if (scan->points.empty()) {
    stats.countSkip(stream, skip_reason::kEmptyScan);
    return;
  }
  push(stream, std::shared_ptr<const LidarScan>(std::move(scan)));
}

void RawlogSource::Impl::push(std::string stream, SensorPayload payload) {
  const Time t = stampOf(payload);
  if (std::isfinite(t) && !(t >= first_stamp)) first_stamp = t;  // the earliest (NaN: none yet)
  buffer.push(SensorMessage{std::move(stream), std::move(payload)});
  ++messages_pushed;
}

RawlogSource::RawlogSource(const std::string& path, const RawlogSourceOptions& options)
    : impl_(std::make_unique<Impl>(path, options)) {}

RawlogSource::~RawlogSource() = default;

std::optional<SensorMessage> RawlogSource::next() {
  while (true) {
    if (auto message = impl_->buffer.popReady()) return message;
    if (!impl_->readEntry()) return impl_->buffer.popAny();
  }
}

/** Rawlogs have no index, so the end is unknown (NaN) until the file has been read. */
std::pair<Time, Time> RawlogSource::timeSpan() const {
  return {impl_->first_stamp, std::numeric_limits<double>::quiet_NaN()};
}

const InputStats& RawlogSource::stats() const { return impl_->stats; }

}  // namespace ins_ndt_fdie
