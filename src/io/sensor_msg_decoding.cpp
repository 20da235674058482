/** @brief ROS sensor messages -> plugin sample types (bag reader and nodelet host). */
#include "sensor_msg_decoding.h"

#include "pointcloud2_decoding.h"

#include <cmath>

namespace ins_ndt_fdie {
namespace {

GnssFixStatus statusFromRos(int8_t status) {
  switch (status) {
    case sensor_msgs::NavSatStatus::STATUS_FIX:
      return GnssFixStatus::kSingle;
    case sensor_msgs::NavSatStatus::STATUS_SBAS_FIX:
      return GnssFixStatus::kSbas;
    case sensor_msgs::NavSatStatus::STATUS_GBAS_FIX:
      return GnssFixStatus::kDgnss;
    default:
      return GnssFixStatus::kNoFix;
  }
}

GnssVelocity velocityFromTwist(const geometry_msgs::Twist& twist, const double* covariance6x6) {
  GnssVelocity v;
  v.velocity_enu_mps = {twist.linear.x, twist.linear.y, twist.linear.z};
  if (covariance6x6) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) v.covariance_enu_m2ps2(r, c) = covariance6x6[r * 6 + c];
    v.covariance_known = v.covariance_enu_m2ps2.diagonal().minCoeff() > 0.0;
  }
  return v;
}

}  // namespace

ImuSample decodeImu(const sensor_msgs::Imu& m) {
  ImuSample s;
  s.t = m.header.stamp.toSec();
  s.specific_force_mps2 = {m.linear_acceleration.x, m.linear_acceleration.y,
                           m.linear_acceleration.z};
  s.angular_rate_radps = {m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z};
  const Eigen::Quaterniond q(m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z);
  s.has_orientation = m.orientation_covariance[0] != -1.0 && std::abs(q.norm() - 1.0) < 1e-3;
  if (s.has_orientation) s.orientation = q.normalized();
  return s;
}

std::optional<GnssFix> decodeFix(const sensor_msgs::NavSatFix& m, const std::string& stream,
                                 InputStats& stats) {
  GnssFix f;
  f.t = m.header.stamp.toSec();
  f.latitude_deg = m.latitude;
  f.longitude_deg = m.longitude;
  f.height_m = m.altitude;
  f.status = statusFromRos(m.status.status);
  f.covariance_known =
      m.position_covariance_type != sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  for (int i = 0; i < 9; ++i) f.covariance_enu_m2(i / 3, i % 3) = m.position_covariance[i];
  if (!f.isValid()) {
    stats.countSkip(stream, skip_reason::kNoFixStatus);
    return std::nullopt;
  }
  return f;
}

GnssVelocity decodeVelocity(const geometry_msgs::TwistWithCovarianceStamped& m) {
  GnssVelocity v = velocityFromTwist(m.twist.twist, m.twist.covariance.data());
  v.t = m.header.stamp.toSec();
  return v;
}

GnssVelocity decodeVelocity(const geometry_msgs::TwistStamped& m) {
  GnssVelocity v = velocityFromTwist(m.twist, nullptr);
  v.t = m.header.stamp.toSec();
  return v;
}

WheelSpeed wheelSpeedFrom(const GnssVelocity& twist) {
  WheelSpeed w;
  w.t = twist.t;
  w.speed_mps = twist.velocity_enu_mps.x();
  return w;
}

std::shared_ptr<const LidarScan> decodeScan(const sensor_msgs::PointCloud2& m,
                                            const std::string& stream, InputStats& stats) {
  PointCloud2Decoding d = decodePointCloud2(m);
  if (!d.error.empty()) {
    stats.countSkip(stream, skip_reason::kUndecodableScan);
    return nullptr;
  }
  if (d.non_finite_points)
    stats.countSkip(stream, skip_reason::kNonFinitePoint, d.non_finite_points);
  if (!d.has_time_field) stats.countSkip(stream, skip_reason::kNoPointTime);
  if (d.scan.points.empty()) {
    stats.countSkip(stream, skip_reason::kEmptyScan);
    return nullptr;
  }
  return std::make_shared<const LidarScan>(std::move(d.scan));
}

std::vector<StaticTransform> decodeStaticTransforms(const tf2_msgs::TFMessage& m) {
  std::vector<StaticTransform> out;
  for (const auto& t : m.transforms) {
    StaticTransform s;
    s.parent = t.header.frame_id, s.child = t.child_frame_id;
    const auto& r = t.transform.rotation;
    s.parent_from_child.linear() =
        Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
    s.parent_from_child.translation() = Eigen::Vector3d(
        t.transform.translation.x, t.transform.translation.y, t.transform.translation.z);
    out.push_back(s);
  }
  return out;
}

}  // namespace ins_ndt_fdie
