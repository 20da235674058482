/** @brief ROS sensor messages (Imu, NavSatFix, Twist) -> the plain sensor types of the core. */
#pragma once

#include <ins_ndt_fdie/types.h>
#include <geometry_msgs/Twist.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>

namespace ins_ndt_fdie {

/** Stamp, specific force, angular rate; the orientation when REP-145 says there is one. */
ImuSample decodeImu(const sensor_msgs::Imu& m);

/** Position, fix status (no fix -> kNoFix) and the covariance when its type is known. */
GnssFix decodeFix(const sensor_msgs::NavSatFix& m);

/** Linear velocity ENU; the covariance (rows/columns 0-2 of the 6x6) when given and positive. */
GnssVelocity decodeVelocity(const geometry_msgs::Twist& twist, const double* covariance6x6);

}  // namespace ins_ndt_fdie
