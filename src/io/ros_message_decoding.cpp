/** @brief ROS sensor messages (Imu, NavSatFix, Twist) -> the plain sensor types of the core. */
#include "ros_message_decoding.h"

#include <cmath>

namespace ins_ndt_fdie {
namespace {

GnssFixStatus statusFromRos(int8_t status) {
  switch (status) {
    case sensor_msgs::NavSatStatus::STATUS_FIX: return GnssFixStatus::kSingle;
    case sensor_msgs::NavSatStatus::STATUS_SBAS_FIX: return GnssFixStatus::kSbas;
    case sensor_msgs::NavSatStatus::STATUS_GBAS_FIX: return GnssFixStatus::kDgnss;
    default: return GnssFixStatus::kNoFix;
  }
}

}  // namespace

ImuSample decodeImu(const sensor_msgs::Imu& m) {
  ImuSample s;
  s.t = m.header.stamp.toSec();
  s.specific_force_mps2 = {m.linear_acceleration.x, m.linear_acceleration.y, m.linear_acceleration.z};
  s.angular_rate_radps = {m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z};
  const Eigen::Quaterniond q(m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z);
  // REP-145: orientation_covariance[0] == -1 means "no orientation".
  s.has_orientation = m.orientation_covariance[0] != -1.0 && std::abs(q.norm() - 1.0) < 1e-3;
  if (s.has_orientation) s.orientation = q.normalized();
  return s;
}

GnssFix decodeFix(const sensor_msgs::NavSatFix& m) {
  GnssFix f;
  f.t = m.header.stamp.toSec();
  f.latitude_deg = m.latitude;
  f.longitude_deg = m.longitude;
  f.height_m = m.altitude;
  f.status = statusFromRos(m.status.status);
  f.covariance_known = m.position_covariance_type != sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  for (int i = 0; i < 9; ++i) f.covariance_enu_m2(i / 3, i % 3) = m.position_covariance[i];
  return f;
}

GnssVelocity decodeVelocity(const geometry_msgs::Twist& twist, const double* covariance6x6) {
  GnssVelocity v;
  v.velocity_enu_mps = {twist.linear.x, twist.linear.y, twist.linear.z};
  if (covariance6x6) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) v.covariance_enu_m2ps2(r, c) = covariance6x6[r * 6 + c];
    v.covariance_known = v.covariance_enu_m2ps2.diagonal().minCoeff() > 0.0;
  }
  return v;
}

}  // namespace ins_ndt_fdie
