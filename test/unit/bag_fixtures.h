/** @brief Writes small bags with chosen (also bad) messages for reader and pipeline tests. */
#pragma once

#include <geometry_msgs/TwistStamped.h>
#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>

#include <cstring>
#include <string>

namespace ins_ndt_fdie::test {

inline sensor_msgs::NavSatFix makeFix(double t, double lat, double lon, double h,
                                      int8_t status = sensor_msgs::NavSatStatus::STATUS_FIX) {
  sensor_msgs::NavSatFix m;
  m.header.stamp.fromSec(t);
  m.latitude = lat;
  m.longitude = lon;
  m.altitude = h;
  m.status.status = status;
  m.position_covariance = {4, 0, 0, 0, 4, 0, 0, 0, 16};
  m.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
  return m;
}

inline sensor_msgs::Imu makeImu(double t) {
  sensor_msgs::Imu m;
  m.header.stamp.fromSec(t);
  m.linear_acceleration.z = 9.8;
  m.angular_velocity.z = 0.01;
  m.orientation_covariance[0] = -1;
  return m;
}

/** A cloud with fields x y z intensity ring time (float32, uint16 ring) like the Velodyne driver.
 */
inline sensor_msgs::PointCloud2 makeCloud(double t, int points, bool with_time = true,
                                          bool with_nan = false) {
  sensor_msgs::PointCloud2 c;
  c.header.stamp.fromSec(t);
  c.header.frame_id = "velodyne";
  auto add = [&c](const std::string& name, uint32_t offset, uint8_t type) {
    sensor_msgs::PointField f;
    f.name = name, f.offset = offset, f.datatype = type, f.count = 1;
    c.fields.push_back(f);
  };
  add("x", 0, sensor_msgs::PointField::FLOAT32);
  add("y", 4, sensor_msgs::PointField::FLOAT32);
  add("z", 8, sensor_msgs::PointField::FLOAT32);
  add("intensity", 12, sensor_msgs::PointField::FLOAT32);
  add("ring", 16, sensor_msgs::PointField::UINT16);
  if (with_time) add("time", 18, sensor_msgs::PointField::FLOAT32);
  c.point_step = 22;
  c.width = points, c.height = 1;
  c.row_step = c.point_step * c.width;
  c.is_dense = !with_nan;
  c.data.resize(c.row_step);
  for (int i = 0; i < points; ++i) {
    uint8_t* p = c.data.data() + i * c.point_step;
    const float xyz_i[4] = {static_cast<float>(i), 1.0f, (with_nan && i == 0) ? NAN : 0.5f, 7.0f};
    const uint16_t ring = static_cast<uint16_t>(i % 16);
    const float time = 0.1f * i / points;
    std::memcpy(p, xyz_i, 16);
    std::memcpy(p + 16, &ring, 2);
    if (with_time) std::memcpy(p + 18, &time, 4);
  }
  return c;
}

}  // namespace ins_ndt_fdie::test
