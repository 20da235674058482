/** @brief Fuzzes PointCloud2 decoding: the bytes are a serialized sensor_msgs/PointCloud2. */
#include "pointcloud2_decoding.h"
#include "ros_message_bounds.h"
#include "fuzz_target.h"

INS_NDT_FDIE_FUZZ_TARGET(pointcloud2) {
  sensor_msgs::PointCloud2 cloud;
  if (!ins_ndt_fdie::pointCloud2LengthsFit(data, size)) return 0;  // the reader skips it too
  try {
    ros::serialization::IStream stream(const_cast<uint8_t*>(data), static_cast<uint32_t>(size));
    ros::serialization::deserialize(stream, cloud);
  } catch (const ros::Exception&) {
    return 0;  // not a cloud: the bag reader counts it as undecodable_message
  }
  const ins_ndt_fdie::PointCloud2Decoding d = ins_ndt_fdie::decodePointCloud2(cloud);
  if (!d.error.empty()) return 0;
  for (const auto& p : d.scan.points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) __builtin_trap();
  return 0;
}
