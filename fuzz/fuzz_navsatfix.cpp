/**
 * @brief Fuzzes the fix conversion: the bytes are a serialized sensor_msgs/NavSatFix, decoded
 * as the bag reader does, checked as every source does (TimeOrderingBuffer), then made the
 * datum and converted to local ENU as the pipeline does with the first fix. A fix that passes
 * the source's checks must convert without an error and to finite coordinates.
 */
#include <ins_ndt_fdie/geodesy.h>
#include <ins_ndt_fdie/sensor_source.h>

#include "ros_message_bounds.h"
#include "sensor_msg_decoding.h"
#include "fuzz_target.h"

INS_NDT_FDIE_FUZZ_TARGET(navsatfix) {
  using namespace ins_ndt_fdie;
  sensor_msgs::NavSatFix message;
  if (!ins_ndt_fdie::headerLengthFits(data, size)) return 0;  // the reader skips it too
  try {
    ros::serialization::IStream stream(const_cast<uint8_t*>(data), static_cast<uint32_t>(size));
    ros::serialization::deserialize(stream, message);
  } catch (const ros::Exception&) {
    return 0;
  }
  InputStats stats;
  const std::optional<GnssFix> fix = decodeFix(message, "/gnss/fix", stats);
  if (!fix) return 0;  // no fix status: skipped and counted
  TimeOrderingBuffer buffer(0.5, &stats);
  buffer.push({"/gnss/fix", *fix});
  const auto accepted = buffer.popAny();
  if (!accepted) return 0;  // skipped and counted
  const GnssFix& f = std::get<GnssFix>(accepted->payload);
  const Datum datum = Datum::fromOrigin({f.latitude_deg, f.longitude_deg, f.height_m});
  const Eigen::Vector3d enu = datum.toEnu({f.latitude_deg + 1e-4, f.longitude_deg, f.height_m});
  if (!enu.allFinite()) __builtin_trap();
  return 0;
}
