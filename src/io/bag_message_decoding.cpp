/** @brief One bag message of a sensor role -> the source's buffer, or a counted skip. */
#include "bag_message_decoding.h"

#include "ros_message_bounds.h"
#include "sensor_msg_decoding.h"

#include <boost/make_shared.hpp>

#include <type_traits>

namespace ins_ndt_fdie {
namespace {

/** The length checks that fit each type (see ros_message_bounds.h). */
template <class T>
bool lengthsFit(const std::vector<uint8_t>& bytes) {
  if constexpr (std::is_same_v<T, sensor_msgs::PointCloud2>) {
    return pointCloud2LengthsFit(bytes.data(), bytes.size());
  } else {
    return headerLengthFits(bytes.data(), bytes.size());
  }
}

/**
 * The message as T; nullptr (and a counted skip) when its connection has another type or its
 * bytes do not deserialize as T (a message of another type written under T's connection, a
 * corrupt length). Errors of the bag itself (a broken chunk) are not caught here: they end the
 * reading.
 */
template <class T>
boost::shared_ptr<T> instantiateOrSkip(const RawBagMessage& m, InputStats& stats) {
  const std::string md5sum = ros::message_traits::MD5Sum<T>::value();
  if (m.md5sum != md5sum && m.md5sum != "*") {
    stats.countSkip(m.topic, "wrong_message_type");
    return nullptr;
  }
  const std::vector<uint8_t>& bytes = m.bytes;
  auto message = boost::make_shared<T>();
  try {
    if (!lengthsFit<T>(bytes)) throw ros::serialization::StreamOverrunException("length prefix");
    ros::serialization::IStream stream(const_cast<uint8_t*>(bytes.data()),
                                       static_cast<uint32_t>(bytes.size()));
    ros::serialization::deserialize(stream, *message);
  } catch (const ros::serialization::StreamOverrunException&) {
    stats.countSkip(m.topic, "undecodable_message");
    return nullptr;
  }
  return message;
}

}  // namespace

void decodeBagMessage(const std::string& role, const RawBagMessage& m, TimeOrderingBuffer& buffer,
                      InputStats& stats) {
  const std::string& topic = m.topic;
  if (role == "imu") {
    if (auto msg = instantiateOrSkip<sensor_msgs::Imu>(m, stats))
      buffer.push({topic, decodeImu(*msg)});
  } else if (role == "gnss_fix") {
    auto msg = instantiateOrSkip<sensor_msgs::NavSatFix>(m, stats);
    if (!msg) return;
    if (auto fix = decodeFix(*msg, topic, stats)) buffer.push({topic, *fix});
  } else if (role == "gnss_velocity" || role == "wheel_speed") {
    GnssVelocity v;
    if (m.datatype == "geometry_msgs/TwistWithCovarianceStamped") {
      auto msg = instantiateOrSkip<geometry_msgs::TwistWithCovarianceStamped>(m, stats);
      if (!msg) return;
      v = decodeVelocity(*msg);
    } else {
      auto msg = instantiateOrSkip<geometry_msgs::TwistStamped>(m, stats);
      if (!msg) return;
      v = decodeVelocity(*msg);
    }
    if (role == "gnss_velocity") return buffer.push({topic, v});
    buffer.push({topic, wheelSpeedFrom(v)});
  } else if (role == "lidar") {
    auto msg = instantiateOrSkip<sensor_msgs::PointCloud2>(m, stats);
    if (!msg) return;
    if (auto scan = decodeScan(*msg, topic, stats)) buffer.push({topic, std::move(scan)});
  }
}

}  // namespace ins_ndt_fdie
