/** @brief sensor_msgs/PointCloud2 (Velodyne driver layout) -> LidarScan, with counted drops. */
#pragma once

#include <ins_ndt_fdie/types.h>
#include <sensor_msgs/PointCloud2.h>

#include <string>

namespace ins_ndt_fdie {

struct PointCloud2Decoding {
  LidarScan scan;
  size_t non_finite_points = 0;  ///< dropped
  bool has_time_field = false;
  std::string error;  ///< non-empty: the cloud could not be decoded at all (e.g. no x/y/z)
};

/**
 * Decodes x, y, z (float32/float64), intensity, ring and per-point time (field `time` in
 * seconds from the scan start as the ROS Velodyne driver writes it, or `t` in nanoseconds as
 * Ouster drivers do). The scan stamp is header.stamp. Big-endian clouds are rejected.
 */
PointCloud2Decoding decodePointCloud2(const sensor_msgs::PointCloud2& cloud);

}  // namespace ins_ndt_fdie
