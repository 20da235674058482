/** @brief The layout walk of MRPT 2.5's serialized observations (rawlog entries). */
#include "rawlog_object_check.h"

#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/obs/CObservationIMU.h>
#include <mrpt/obs/CObservationVelodyneScan.h>

#include <cstring>
#include <set>

namespace ins_ndt_fdie {
namespace {

namespace gnss = mrpt::obs::gnss;
constexpr uint8_t kNewFormatFlag = 0x80;     ///< set in the class-name length byte since MRPT 0.5.5
constexpr uint8_t kEndFlag = 0x88;           ///< MRPT's SERIALIZATION_END_FLAG after each object
constexpr size_t kTimestampBytes = 8;        ///< mrpt::Clock::time_point: int64 ticks
constexpr size_t kNestedObjectMinBytes = 2;  ///< a class-name byte and the end flag
/** The deepest nesting of the modelled classes: a sensory frame's observation's pose's matrix. */
constexpr int kMaxNesting = 4;

struct NotModelled {};
struct CorruptLength {
  std::string detail;
};

/** The object's class name without its namespace (old rawlogs store "CObservationGPS"). */
std::string unqualified(const std::string& class_name) {
  const size_t colon = class_name.rfind("::");
  return colon == std::string::npos ? class_name : class_name.substr(colon + 2);
}

class ObjectWalker {
 public:
  explicit ObjectWalker(RawlogLookaheadStream& stream) : stream_(stream) {}

  /** One object with its header and end flag; `expected` (unqualified) or any class if empty. */
  void object(const std::string& expected = "");
  uint64_t bytesWalked() const { return offset_; }

 private:
  template <class T>
  T read() {
    T value;
    if (!stream_.peek(offset_, &value, sizeof(T))) throw NotModelled{};  // MRPT reports the EOF
    offset_ += sizeof(T);
    return value;
  }
  /** Fixed-size fields: their end past the file is a truncation, which MRPT reports itself. */
  void skip(uint64_t bytes) {
    if (!stream_.hasBytes(offset_ + bytes)) throw NotModelled{};
    offset_ += bytes;
  }
  /** `count` elements of at least `element_bytes` each must fit in the rest of the file. */
  void requireFits(uint64_t count, uint64_t element_bytes, const char* field) {
    const bool overflows = element_bytes > 0 && count > (UINT64_MAX - offset_) / element_bytes;
    if (overflows || !stream_.hasBytes(offset_ + count * element_bytes)) {
      throw CorruptLength{class_ + "." + field + ": " + std::to_string(count) + " x " +
                          std::to_string(element_bytes) + " bytes, beyond the end of the file"};
    }
  }
  /** A uint32 count, then that many elements of `element_bytes` (std::string, POD vectors). */
  uint32_t counted(uint64_t element_bytes, const char* field) {
    const auto count = read<uint32_t>();
    requireFits(count, element_bytes, field);
    offset_ += count * element_bytes;
    return count;
  }
  void string(const char* field) { counted(1, field); }
  /** A serialized bool (one byte; read as a byte: not every byte is a valid bool). */
  bool flag() { return read<uint8_t>() != 0; }
  /** MRPT's templated std::vector<T> format: "std::vector", the type name, a count, elements. */
  uint32_t templatedVectorCount(uint64_t element_min_bytes, const char* field) {
    string(field);
    string(field);
    const auto count = read<uint32_t>();
    requireFits(count, element_min_bytes, field);
    return count;
  }

  void body(const std::string& name, int version);
  void gps(int version);
  void gpsBeforeVersion10(int version);
  void topconPzsFields(int version);
  void gnssMessage();
  void imu(int version);
  void velodyne(int version);
  void pose(int version);
  void sensoryFrame(int version);
  void matrix(uint64_t element_bytes);

  RawlogLookaheadStream& stream_;
  uint64_t offset_ = 0;  ///< bytes past the stream's read position
  std::string class_;    ///< the class being walked (for the detail)
  int nesting_ = 0;      ///< objects being walked (1: the entry itself)
};

void ObjectWalker::object(const std::string& expected) {
  const auto length_byte = read<uint8_t>();
  const bool new_format = (length_byte & kNewFormatFlag) != 0;
  if (!new_format) skip(3);  // the old format's uint32 name length: three zero bytes
  const size_t name_length = length_byte & 0x7F;
  std::string name(name_length, '\0');
  if (!stream_.peek(offset_, name.data(), name_length)) throw NotModelled{};
  offset_ += name_length;
  if (name == "nullptr") {
    if (new_format) skip(1);
    return;
  }
  const int version = new_format ? read<uint8_t>() : read<int32_t>();
  const std::string unqualified_name = unqualified(name);
  if (!expected.empty() && unqualified_name != expected) throw NotModelled{};  // MRPT throws
  if (nesting_ == kMaxNesting) throw NotModelled{};
  const std::string outer_class = class_;
  class_ = unqualified_name;
  ++nesting_;
  body(unqualified_name, version);
  --nesting_;
  class_ = outer_class;
  if (new_format && read<uint8_t>() != kEndFlag) throw NotModelled{};  // MRPT throws
}

void ObjectWalker::body(const std::string& name, int version) {
  if (name == "CObservationGPS") {
    gps(version);
  } else if (name == "CObservationIMU") {
    imu(version);
  } else if (name == "CObservationVelodyneScan") {
    velodyne(version);
  } else if (name == "CObservationComment" && version == 0) {
    string("text");
    skip(kTimestampBytes);
  } else if (name == "CSensoryFrame") {
    sensoryFrame(version);
  } else if (name == "CPose3D") {
    pose(version);
  } else if ((name == "CMatrixF" || name == "CMatrixD") && version == 0) {
    matrix(name == "CMatrixF" ? sizeof(float) : sizeof(double));
  } else {
    throw NotModelled{};
  }
}

void ObjectWalker::gps(int version) {
  if (version < 10) {
    gpsBeforeVersion10(version);
    return;
  }
  if (version > 11) throw NotModelled{};
  skip(2 * kTimestampBytes);  // timestamp, originalReceivedTimestamp
  string("sensorLabel");
  object("CPose3D");
  if (version >= 11) skip(sizeof(bool));  // has_satellite_timestamp
  const auto messages = read<uint32_t>();
  requireFits(messages, sizeof(int32_t), "messages");
  for (uint32_t i = 0; i < messages; ++i) gnssMessage();
}

/** CObservationGPS versions 0-9: fixed GGA/RMC/PZS fields read one by one (MRPT_READ_POD). */
void ObjectWalker::gpsBeforeVersion10(int version) {
  if (version < 0) throw NotModelled{};
  gnss::Message_NMEA_GGA::content_t gga;
  gnss::Message_NMEA_RMC::content_t rmc;
  if (version == 0) {
    if (flag()) skip(sizeof(gga));
    if (flag()) skip(sizeof(rmc));
    return;
  }
  if (version >= 3) skip(kTimestampBytes);
  if (flag()) {
    skip(sizeof(gga.UTCTime.hour) + sizeof(gga.UTCTime.minute) + sizeof(gga.UTCTime.sec));
    skip(sizeof(gga.latitude_degrees) + sizeof(gga.longitude_degrees) + sizeof(gga.fix_quality) +
         sizeof(gga.altitude_meters));
    if (version >= 9) {
      skip(sizeof(gga.geoidal_distance) + sizeof(gga.orthometric_altitude) +
           sizeof(gga.corrected_orthometric_altitude));
    }
    skip(sizeof(gga.satellitesUsed) + sizeof(gga.thereis_HDOP) + sizeof(gga.HDOP));
  }
  if (flag()) {
    skip(sizeof(rmc.UTCTime.hour) + sizeof(rmc.UTCTime.minute) + sizeof(rmc.UTCTime.sec));
    skip(sizeof(rmc.validity_char) + sizeof(rmc.latitude_degrees) + sizeof(rmc.longitude_degrees) +
         sizeof(rmc.speed_knots) + sizeof(rmc.direction_degrees));
  }
  if (version > 1) string("sensorLabel");
  if (version >= 4) object("CPose3D");
  if (version >= 5 && flag()) topconPzsFields(version);
  if (version >= 7 && flag()) throw NotModelled{};  // MRPT 2.5 throws on these SATS
}

void ObjectWalker::topconPzsFields(int version) {
  const gnss::Message_TOPCON_PZS pzs;
  skip(sizeof(pzs.latitude_degrees) + sizeof(pzs.longitude_degrees) + sizeof(pzs.height_meters) +
       sizeof(pzs.RTK_height_meters) + sizeof(pzs.PSigma) + sizeof(pzs.angle_transmitter));
  skip(sizeof(pzs.nId) + sizeof(pzs.Fix) + sizeof(pzs.TXBattery) + sizeof(pzs.RXBattery) +
       sizeof(pzs.error));
  if (version < 6) return;
  skip(sizeof(pzs.hasCartesianPosVel) + 3 * sizeof(pzs.cartesian_x) + 3 * sizeof(pzs.cartesian_vx));
  skip(sizeof(pzs.hasPosCov) + pzs.pos_covariance.size() * sizeof(float));
  skip(sizeof(pzs.hasVelCov) + pzs.vel_covariance.size() * sizeof(float));
  skip(sizeof(pzs.hasStats) + sizeof(pzs.stats_GPS_sats_used) +
       sizeof(pzs.stats_GLONASS_sats_used));
  if (version >= 8) skip(sizeof(pzs.stats_rtk_fix_progress));
}

/** The GNSS messages MRPT 2.5 stores as a binary block: a byte count, then the bytes. */
bool isBinaryBlockMessage(int32_t type) {
  static const std::set<int32_t> kTypes = {
      gnss::NMEA_GGA,         gnss::NMEA_GSA,          gnss::NMEA_RMC,        gnss::NMEA_ZDA,
      gnss::NMEA_VTG,         gnss::NMEA_GLL,          gnss::NV_OEM6_BESTPOS, gnss::NV_OEM6_INSPVAS,
      gnss::NV_OEM6_RXSTATUS, gnss::NV_OEM6_RAWEPHEM,  gnss::NV_OEM6_RAWIMUS, gnss::NV_OEM6_MARKPOS,
      gnss::NV_OEM6_MARKTIME, gnss::NV_OEM6_MARK2TIME, gnss::NV_OEM6_IONUTC};
  return kTypes.count(type) > 0;
}

/**
 * One message of CObservationGPS v10+: its type, then its internal_readFromStream() layout.
 * The type stays an int32 (a value outside gnss_message_type_t is not a valid enum value).
 */
void ObjectWalker::gnssMessage() {
  const auto type = read<int32_t>();
  switch (type) {
    case gnss::TOPCON_PZS: {
      const gnss::Message_TOPCON_PZS pzs;
      skip(sizeof(pzs.latitude_degrees) * 4 + sizeof(pzs.PSigma) + sizeof(pzs.angle_transmitter));
      skip(5 * sizeof(uint8_t) + sizeof(bool) + 6 * sizeof(pzs.cartesian_x) + sizeof(bool));
      object("CMatrixF");  // pos_covariance
      skip(sizeof(bool));
      object("CMatrixF");  // vel_covariance
      skip(sizeof(bool) + 3 * sizeof(uint8_t));
      return;
    }
    case gnss::TOPCON_SATS:
      counted(sizeof(uint8_t), "USIs");
      counted(sizeof(int8_t), "ELs");
      counted(sizeof(int16_t), "AZs");
      return;
    case gnss::NV_OEM6_GENERIC_FRAME:
    case gnss::NV_OEM6_GENERIC_SHORT_FRAME: {
      skip(type == gnss::NV_OEM6_GENERIC_FRAME ? sizeof(gnss::nv_oem6_header_t)
                                               : sizeof(gnss::nv_oem6_short_header_t));
      const auto body_bytes = read<uint32_t>();
      requireFits(body_bytes, 1, "msg_body");
      if (body_bytes > 0) skip(sizeof(uint32_t));  // MRPT 2.5 reads 4 bytes of the body only
      return;
    }
    case gnss::NV_OEM6_RANGECMP:
    case gnss::NV_OEM6_VERSION: {
      skip(sizeof(uint32_t) + sizeof(gnss::nv_oem6_header_t));  // expected_msg_len, header
      const size_t element_bytes = type == gnss::NV_OEM6_RANGECMP
                                       ? sizeof(gnss::Message_NV_OEM6_RANGECMP::TCompressedRangeLog)
                                       : sizeof(gnss::Message_NV_OEM6_VERSION::TComponentVersion);
      counted(element_bytes, type == gnss::NV_OEM6_RANGECMP ? "obs_data" : "components");
      return;
    }
    default:
      if (!isBinaryBlockMessage(type)) throw NotModelled{};  // unknown to MRPT: it throws
      counted(1, "binary message");
      return;
  }
}

void ObjectWalker::imu(int version) {
  if (version < 1 || version > 4) throw NotModelled{};  // v0 stored a CVectorFloat
  object("CPose3D");
  using mrpt::obs::CObservationIMU;
  if (version == 4) {
    skip(sizeof(CObservationIMU::dataIsPresent) + kTimestampBytes +
         sizeof(CObservationIMU::rawMeasurements));
  } else {
    counted(sizeof(uint8_t), "dataIsPresent");
    skip(kTimestampBytes);
    counted(sizeof(double), "rawMeasurements");
  }
  string("sensorLabel");
}

void ObjectWalker::velodyne(int version) {
  if (version < 0 || version > 2) throw NotModelled{};
  skip(kTimestampBytes);
  string("sensorLabel");
  skip(2 * sizeof(double));  // minRange, maxRange
  object("CPose3D");
  counted(sizeof(mrpt::obs::CObservationVelodyneScan::TVelodyneRawPacket), "scan_packets");
  counted(sizeof(mrpt::obs::VelodyneCalibration::PerLaserCalib), "laser_corrections");
  for (const char* field : {"point_cloud.x", "point_cloud.y", "point_cloud.z"}) {
    counted(sizeof(float), field);
  }
  counted(sizeof(uint8_t), "point_cloud.intensity");
  if (version >= 1) skip(sizeof(bool));  // has_satellite_timestamp
  if (version < 2) return;
  const auto stamps = templatedVectorCount(kTimestampBytes, "point_cloud.timestamp");
  offset_ += uint64_t{stamps} * kTimestampBytes;
  counted(sizeof(float), "point_cloud.azimuth");
  counted(sizeof(int16_t), "point_cloud.laser_id");
  const auto lasers = templatedVectorCount(sizeof(uint32_t), "point_cloud.pointsForLaserID");
  for (uint32_t i = 0; i < lasers; ++i) counted(sizeof(uint64_t), "point_cloud.pointsForLaserID");
}

void ObjectWalker::pose(int version) {
  switch (version) {
    case 0:
      object("CMatrixF");
      return;
    case 1:
      object("CMatrixD");
      return;
    case 2:
      skip(7 * sizeof(double));  // x y z qr qx qy qz
      return;
    case 3:
      skip(12 * sizeof(double));  // x y z, then the rotation matrix
      return;
    default:
      throw NotModelled{};
  }
}

void ObjectWalker::sensoryFrame(int version) {
  if (version < 0 || version > 2) throw NotModelled{};
  if (version < 2) skip(sizeof(uint32_t));  // ID
  if (version == 0) skip(kTimestampBytes);
  const auto observations = read<uint32_t>();
  requireFits(observations, kNestedObjectMinBytes, "observations");
  for (uint32_t i = 0; i < observations; ++i) object();
}

/** CMatrixF / CMatrixD: rows and columns (uint32 each), then the elements. */
void ObjectWalker::matrix(uint64_t element_bytes) {
  const uint64_t rows = read<uint32_t>();
  const uint64_t cols = read<uint32_t>();
  requireFits(rows * cols, element_bytes, "elements");
  offset_ += rows * cols * element_bytes;
}

}  // namespace

RawlogObjectCheck checkNextRawlogObject(RawlogLookaheadStream& stream) {
  RawlogObjectCheck check;
  try {
    ObjectWalker walker(stream);
    walker.object();
    check.bytes = walker.bytesWalked();
  } catch (const NotModelled&) {
    check.status = RawlogObjectCheck::Status::kNotModelled;
  } catch (const CorruptLength& corrupt) {
    check.status = RawlogObjectCheck::Status::kCorruptLength;
    check.detail = corrupt.detail;
  }
  return check;
}

}  // namespace ins_ndt_fdie
