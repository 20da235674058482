/** @brief One bag message of a sensor role -> the source's buffer, or a counted skip. */
#pragma once

#include <ins_ndt_fdie/sensor_source.h>

#include <cstdint>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/** One message as the bag stores it: its connection's topic and type, record time, bytes. */
struct RawBagMessage {
  std::string topic;
  std::string datatype;
  std::string md5sum;
  double record_time_s = 0.0;
  std::vector<uint8_t> bytes;
};

/**
 * Decodes the message for its role (imu, gnss_fix, gnss_velocity, wheel_speed, lidar) and
 * pushes it into the buffer. Counted skips: wrong_message_type (another type's connection),
 * undecodable_message (bytes that do not deserialize, a length prefix beyond them), and the
 * decoders' own (no_fix_status, undecodable_scan, non_finite_point, no_point_time, empty_scan).
 */
void decodeBagMessage(const std::string& role, const RawBagMessage& message,
                      TimeOrderingBuffer& buffer, InputStats& stats);

}  // namespace ins_ndt_fdie
