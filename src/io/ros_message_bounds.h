/**
 * @brief Length checks on serialized ROS messages before deserializing them: ROS's deserializer
 * allocates a vector or string of the length it reads before it notices that the bytes end, so
 * one corrupt length prefix (a flipped bit in a bag) would allocate gigabytes.
 */
#pragma once

#include <cstddef>
#include <cstdint>

namespace ins_ndt_fdie {

/**
 * For messages whose only variable-length field is header.frame_id (sensor_msgs/Imu,
 * NavSatFix, geometry_msgs/TwistStamped, TwistWithCovarianceStamped): true when that length
 * fits in the bytes.
 */
bool headerLengthFits(const uint8_t* data, size_t size);

/** sensor_msgs/PointCloud2: true when every length prefix (frame_id, fields and their names,
 *  data) fits in the bytes. */
bool pointCloud2LengthsFit(const uint8_t* data, size_t size);

}  // namespace ins_ndt_fdie
