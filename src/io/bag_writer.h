/** @brief Writes sensor messages to a ROS 1 bag as vehicle drivers publish them (no ROS in here).
 */
#pragma once

#include <ins_ndt_fdie/sensor_source.h>

#include <Eigen/Geometry>

#include <memory>
#include <string>

namespace ins_ndt_fdie {

/** Sensor mountings written to /tf_static (parent base_link). */
struct BagExtrinsics {
  Eigen::Isometry3d body_to_lidar = Eigen::Isometry3d::Identity();     ///< base_link -> velodyne
  Eigen::Vector3d lever_arm_body_to_gnss_m = Eigen::Vector3d::Zero();  ///< base_link -> gnss_link
  std::string base_frame = "base_link";
  std::string lidar_frame = "velodyne";
  std::string imu_frame = "imu_link";  ///< identity to base_link (the body is the IMU frame)
  std::string gnss_frame = "gnss_link";
};

/**
 * An lz4-compressed bag. Types: ImuSample -> sensor_msgs/Imu (orientation_covariance[0] = -1
 * without orientation), GnssFix -> sensor_msgs/NavSatFix (ellipsoidal altitude, ENU covariance,
 * STATUS_NO_FIX for outages), GnssVelocity -> geometry_msgs/TwistWithCovarianceStamped
 * (linear.x east, y north, z up), LidarScan -> sensor_msgs/PointCloud2 with the Velodyne
 * driver's fields x y z intensity (float32) ring (uint16) time (float32, s from the scan
 * start), packed. Header stamps and bag times are the data times.
 * Errors (std::runtime_error naming the file): cannot create, write after close.
 */
class BagWriter {
 public:
  explicit BagWriter(const std::string& path);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /** The three static transforms as one tf2_msgs/TFMessage on /tf_static at `stamp`. */
  void writeStaticTransforms(const BagExtrinsics& extrinsics, Time stamp);
  /** Any payload on the topic `msg.stream` (WheelSpeed: TwistStamped, linear.x forward). */
  void write(const SensorMessage& msg);
  void close();
  size_t messagesWritten() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ins_ndt_fdie
