/** @brief Plugin types <-> ROS messages (see conversions.h for the conventions). */
#include "conversions.h"
#include "conversion_helpers.h"

#include <ins_ndt_fdie/attitude.h>

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie::ros_conversions {
namespace {

using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/** Indices of [position, attitude] in the 9-state [p v att] covariance. */
constexpr int kPoseIndex[6] = {0, 1, 2, 6, 7, 8};

Matrix6d poseBlock(const Matrix9d& p) {
  Matrix6d out;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) out(r, c) = p(kPoseIndex[r], kPoseIndex[c]);
  return out;
}

Eigen::Quaterniond toEigen(const geometry_msgs::Quaternion& q) {
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z);
}

geometry_msgs::Quaternion toRos(const Eigen::Quaterniond& q) {
  geometry_msgs::Quaternion m;
  m.w = q.w(), m.x = q.x(), m.y = q.y(), m.z = q.z();
  return m;
}

geometry_msgs::Vector3 toVector3(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x(), m.y = v.y(), m.z = v.z();
  return m;
}

Eigen::Vector3d fromVector3(const geometry_msgs::Vector3& m) { return {m.x, m.y, m.z}; }

/** An unknown block: -1 on the first diagonal entry (ROS) and 0 elsewhere, per REP-145. */
constexpr double kUnknown = -1.0;

}  // namespace

geometry_msgs::Pose toPose(const Eigen::Isometry3d& t) {
  geometry_msgs::Pose p;
  p.position.x = t.translation().x(), p.position.y = t.translation().y();
  p.position.z = t.translation().z();
  const Eigen::Quaterniond q(t.linear());
  p.orientation.w = q.w(), p.orientation.x = q.x(), p.orientation.y = q.y(),
  p.orientation.z = q.z();
  return p;
}

Eigen::Isometry3d fromPose(const geometry_msgs::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = toEigen(p.orientation).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

ros::Time toRosTime(Time t) { return ros::Time(std::max(t, 0.0)); }

ins_ndt_fdie_msgs::NavState toRos(const NavState& s, const std::string& source,
                                  const Frames& frames, uint8_t status) {
  ins_ndt_fdie_msgs::NavState m;
  m.header.stamp = toRosTime(s.t);
  m.header.frame_id = frames.map;
  m.child_frame_id = frames.body;
  m.source = source;
  m.position.x = s.position_enu_m.x(), m.position.y = s.position_enu_m.y();
  m.position.z = s.position_enu_m.z();
  m.velocity = toVector3(s.velocity_enu_mps);
  m.attitude = toRos(s.attitude);
  writeMatrix<9>(s.covariance, m.covariance);
  writeMatrix<6>(poseBlock(s.covariance), m.pose_covariance);
  m.status = status;
  return m;
}

NavState fromRos(const ins_ndt_fdie_msgs::NavState& m) {
  NavState s;
  s.t = m.header.stamp.toSec();
  s.position_enu_m = {m.position.x, m.position.y, m.position.z};
  s.velocity_enu_mps = fromVector3(m.velocity);
  s.attitude = toEigen(m.attitude);
  s.covariance = readMatrix<9>(m.covariance);
  return s;
}

nav_msgs::Odometry toOdometry(const NavSolution& s, const Frames& frames) {
  nav_msgs::Odometry m;
  m.header.stamp = toRosTime(s.state.t);
  m.header.frame_id = frames.map;
  m.child_frame_id = frames.body;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = s.state.position_enu_m;
  if (s.has_attitude) pose.linear() = s.state.attitude.toRotationMatrix();
  m.pose.pose = toPose(pose);
  if (s.has_attitude)
    m.pose.pose.orientation = toRos(s.state.attitude);  // exact, no re-normalizing
  Matrix6d pose_cov = poseBlock(s.state.covariance);
  if (!s.has_attitude) pose_cov.bottomRightCorner<3, 3>() << kUnknown, 0, 0, 0, 0, 0, 0, 0, 0;
  writeMatrix<6>(pose_cov, m.pose.covariance);
  Matrix6d twist_cov = Matrix6d::Zero();
  twist_cov(3, 3) = kUnknown;  // angular rate: not estimated
  if (s.has_velocity) {
    const Eigen::Matrix3d body_from_map = pose.linear().transpose();
    m.twist.twist.linear = toVector3(body_from_map * s.state.velocity_enu_mps);
    twist_cov.topLeftCorner<3, 3>() =
        body_from_map * s.state.covariance.block<3, 3>(3, 3) * body_from_map.transpose();
  } else {
    twist_cov(0, 0) = kUnknown;
  }
  writeMatrix<6>(twist_cov, m.twist.covariance);
  return m;
}

NavSolution fromOdometry(const nav_msgs::Odometry& m, const std::string& solution) {
  NavSolution s;
  s.solution = solution;
  s.state.t = m.header.stamp.toSec();
  const auto& p = m.pose.pose.position;
  s.state.position_enu_m = {p.x, p.y, p.z};
  const Matrix6d pose_cov = readMatrix<6>(m.pose.covariance);
  const Matrix6d twist_cov = readMatrix<6>(m.twist.covariance);
  // No attitude: the unknown mark alone (an unknown but estimated block has -1 on every diagonal).
  s.has_attitude = !(pose_cov(3, 3) == kUnknown && pose_cov(4, 4) == 0.0);
  s.has_velocity = !(twist_cov(0, 0) == kUnknown && twist_cov(1, 1) == 0.0);
  s.state.attitude =
      s.has_attitude ? toEigen(m.pose.pose.orientation) : Eigen::Quaterniond::Identity();
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) s.state.covariance(kPoseIndex[r], kPoseIndex[c]) = pose_cov(r, c);
  if (s.has_velocity) {
    const Eigen::Matrix3d map_from_body = s.state.attitude.toRotationMatrix();
    s.state.velocity_enu_mps = map_from_body * fromVector3(m.twist.twist.linear);
    s.state.covariance.block<3, 3>(3, 3) =
        map_from_body * twist_cov.topLeftCorner<3, 3>() * map_from_body.transpose();
  }
  if (!s.has_attitude)
    s.state.covariance.block<3, 3>(6, 6) = Eigen::Matrix3d::Identity() * kUnknown;
  return s;
}

sensor_msgs::NavSatFix toNavSatFix(const NavSolution& s, const Datum& datum, const Frames& frames) {
  sensor_msgs::NavSatFix m;
  m.header.stamp = toRosTime(s.state.t);
  m.header.frame_id = frames.body;
  const Geodetic g = datum.toGeodetic(s.state.position_enu_m);
  m.latitude = g.latitude_deg, m.longitude = g.longitude_deg, m.altitude = g.height_m;
  m.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  const Eigen::Matrix3d p = s.state.covariance.topLeftCorner<3, 3>();
  writeMatrix<3>(p, m.position_covariance);
  m.position_covariance_type = p.diagonal().minCoeff() >= 0.0
                                   ? sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN
                                   : sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  return m;
}

sensor_msgs::NavSatFix datumToNavSatFix(const Geodetic& origin, const std::string& map_frame) {
  sensor_msgs::NavSatFix m;
  m.header.frame_id = map_frame;
  m.latitude = origin.latitude_deg, m.longitude = origin.longitude_deg,
  m.altitude = origin.height_m;
  m.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  m.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  return m;
}

geometry_msgs::TransformStamped toTransform(const NavState& s, const Frames& frames) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = toRosTime(s.t);
  t.header.frame_id = frames.map;
  t.child_frame_id = frames.body;
  t.transform.translation = toVector3(s.position_enu_m);
  t.transform.rotation = toRos(s.attitude);
  return t;
}

}  // namespace ins_ndt_fdie::ros_conversions
