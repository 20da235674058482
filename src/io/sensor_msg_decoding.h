/**
 * @brief ROS sensor messages -> the plugins' sample types, shared by the bag reader and the
 * ROS nodelet host so both decode (and count the skips of) every message the same way.
 */
#pragma once

#include <ins_ndt_fdie/sensor_source.h>

#include <geometry_msgs/TwistStamped.h>
#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/** REP-145: orientation_covariance[0] == -1 (or a non-unit quaternion) means no orientation. */
ImuSample decodeImu(const sensor_msgs::Imu& m);
/** nullopt (counted as `stream: no_fix_status`) for a fix without a fix status. */
std::optional<GnssFix> decodeFix(const sensor_msgs::NavSatFix& m, const std::string& stream,
                                 InputStats& stats);
/** linear.x east, y north, z up; the covariance is known when its diagonal is positive. */
GnssVelocity decodeVelocity(const geometry_msgs::TwistWithCovarianceStamped& m);
GnssVelocity decodeVelocity(const geometry_msgs::TwistStamped& m);
/** A vehicle speed sent as a twist: linear.x forward. */
WheelSpeed wheelSpeedFrom(const GnssVelocity& twist);
/**
 * The scan of a Velodyne-driver cloud, or nullptr for an undecodable or empty cloud; the
 * skips (undecodable_scan, empty_scan, non_finite_point, no_point_time) are counted.
 */
std::shared_ptr<const LidarScan> decodeScan(const sensor_msgs::PointCloud2& m,
                                            const std::string& stream, InputStats& stats);
/** The transforms of a /tf_static message (quaternions normalized). */
std::vector<StaticTransform> decodeStaticTransforms(const tf2_msgs::TFMessage& m);

}  // namespace ins_ndt_fdie
