/** @brief BagWriter: rosbag storage API, sensor_msgs / geometry_msgs / tf2_msgs encodings. */
#include "bag_writer.h"

#include <geometry_msgs/TwistStamped.h>
#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <cstring>
#include <stdexcept>

namespace ins_ndt_fdie {
namespace {

/** Packed Velodyne-driver layout: x y z intensity (float32), ring (uint16), time (float32). */
constexpr uint32_t kRingOffset = 16, kTimeOffset = 18, kPointStep = 22;

ros::Time rosTime(Time t) {
  ros::Time stamp;
  stamp.fromSec(t);
  return stamp;
}

int8_t rosStatus(GnssFixStatus status) {
  switch (status) {
    case GnssFixStatus::kNoFix:
      return sensor_msgs::NavSatStatus::STATUS_NO_FIX;
    case GnssFixStatus::kSingle:
      return sensor_msgs::NavSatStatus::STATUS_FIX;
    case GnssFixStatus::kSbas:
      return sensor_msgs::NavSatStatus::STATUS_SBAS_FIX;
    default:
      return sensor_msgs::NavSatStatus::STATUS_GBAS_FIX;  // DGNSS and RTK
  }
}

sensor_msgs::Imu toRos(const ImuSample& s, const std::string& frame) {
  sensor_msgs::Imu m;
  m.header.stamp = rosTime(s.t);
  m.header.frame_id = frame;
  m.linear_acceleration.x = s.specific_force_mps2.x();
  m.linear_acceleration.y = s.specific_force_mps2.y();
  m.linear_acceleration.z = s.specific_force_mps2.z();
  m.angular_velocity.x = s.angular_rate_radps.x();
  m.angular_velocity.y = s.angular_rate_radps.y();
  m.angular_velocity.z = s.angular_rate_radps.z();
  if (s.has_orientation) {
    m.orientation.w = s.orientation.w(), m.orientation.x = s.orientation.x();
    m.orientation.y = s.orientation.y(), m.orientation.z = s.orientation.z();
  } else {
    m.orientation_covariance[0] = -1.0;  // REP-145: no orientation estimate
  }
  return m;
}

sensor_msgs::NavSatFix toRos(const GnssFix& f, const std::string& frame) {
  sensor_msgs::NavSatFix m;
  m.header.stamp = rosTime(f.t);
  m.header.frame_id = frame;
  m.status.status = rosStatus(f.status);
  m.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
  m.latitude = f.latitude_deg;
  m.longitude = f.longitude_deg;
  m.altitude = f.height_m;  // ellipsoidal, as NavSatFix specifies
  for (int i = 0; i < 9; ++i) m.position_covariance[i] = f.covariance_enu_m2(i / 3, i % 3);
  const bool diagonal = f.covariance_enu_m2.isDiagonal();
  m.position_covariance_type = !f.covariance_known ? sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN
                               : diagonal ? sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN
                                          : sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN;
  return m;
}

geometry_msgs::TwistWithCovarianceStamped toRos(const GnssVelocity& v, const std::string& frame) {
  geometry_msgs::TwistWithCovarianceStamped m;
  m.header.stamp = rosTime(v.t);
  m.header.frame_id = frame;
  m.twist.twist.linear.x = v.velocity_enu_mps.x();  // east
  m.twist.twist.linear.y = v.velocity_enu_mps.y();  // north
  m.twist.twist.linear.z = v.velocity_enu_mps.z();  // up
  if (v.covariance_known)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m.twist.covariance[r * 6 + c] = v.covariance_enu_m2ps2(r, c);
  return m;
}

sensor_msgs::PointCloud2 toRos(const LidarScan& scan) {
  sensor_msgs::PointCloud2 c;
  c.header.stamp = rosTime(scan.t);
  c.header.frame_id = scan.frame_id;
  const auto add = [&c](const char* name, uint32_t offset, uint8_t type) {
    sensor_msgs::PointField f;
    f.name = name, f.offset = offset, f.datatype = type, f.count = 1;
    c.fields.push_back(f);
  };
  add("x", 0, sensor_msgs::PointField::FLOAT32);
  add("y", 4, sensor_msgs::PointField::FLOAT32);
  add("z", 8, sensor_msgs::PointField::FLOAT32);
  add("intensity", 12, sensor_msgs::PointField::FLOAT32);
  add("ring", kRingOffset, sensor_msgs::PointField::UINT16);
  add("time", kTimeOffset, sensor_msgs::PointField::FLOAT32);
  c.height = 1;
  c.width = static_cast<uint32_t>(scan.points.size());
  c.point_step = kPointStep;
  c.row_step = c.point_step * c.width;
  c.is_bigendian = false;
  c.is_dense = true;  // no-return rays are not written
  c.data.resize(c.row_step);
  uint8_t* out = c.data.data();
  for (const LidarPoint& p : scan.points) {
    const float xyzi[4] = {p.x, p.y, p.z, p.intensity};
    std::memcpy(out, xyzi, sizeof(xyzi));
    std::memcpy(out + kRingOffset, &p.ring, sizeof(p.ring));
    std::memcpy(out + kTimeOffset, &p.time_offset_s, sizeof(p.time_offset_s));
    out += kPointStep;
  }
  return c;
}

geometry_msgs::TransformStamped transform(const std::string& parent, const std::string& child,
                                          const Eigen::Isometry3d& pose, Time stamp) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = rosTime(stamp);
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = pose.translation().x();
  t.transform.translation.y = pose.translation().y();
  t.transform.translation.z = pose.translation().z();
  const Eigen::Quaterniond q(pose.rotation());
  t.transform.rotation.w = q.w(), t.transform.rotation.x = q.x();
  t.transform.rotation.y = q.y(), t.transform.rotation.z = q.z();
  return t;
}

}  // namespace

struct BagWriter::Impl {
  rosbag::Bag bag;
  std::string path;
  BagExtrinsics frames;
  bool open = false;
  size_t written = 0;

  template <class Message>
  void put(const std::string& topic, Time t, const Message& message) {
    if (!open) throw std::runtime_error(path + ": write after close");
    bag.write(topic, rosTime(t), message);
    ++written;
  }
};

BagWriter::BagWriter(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  try {
    impl_->bag.open(path, rosbag::bagmode::Write);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot create the bag: " + e.what());
  }
  impl_->bag.setCompression(rosbag::compression::LZ4);
  impl_->open = true;
}

BagWriter::~BagWriter() {
  try {
    close();
  } catch (...) {  // a destructor must not throw; close() explicitly to see errors
  }
}

void BagWriter::writeStaticTransforms(const BagExtrinsics& extrinsics, Time stamp) {
  impl_->frames = extrinsics;
  Eigen::Isometry3d gnss = Eigen::Isometry3d::Identity();
  gnss.translation() = extrinsics.lever_arm_body_to_gnss_m;
  tf2_msgs::TFMessage message;
  message.transforms.push_back(
      transform(extrinsics.base_frame, extrinsics.lidar_frame, extrinsics.body_to_lidar, stamp));
  message.transforms.push_back(
      transform(extrinsics.base_frame, extrinsics.imu_frame, Eigen::Isometry3d::Identity(), stamp));
  message.transforms.push_back(
      transform(extrinsics.base_frame, extrinsics.gnss_frame, gnss, stamp));
  impl_->put("/tf_static", stamp, message);
}

void BagWriter::write(const SensorMessage& msg) {
  const Time t = stampOf(msg.payload);
  const BagExtrinsics& frames = impl_->frames;
  std::visit(
      [&](const auto& payload) {
        using T = std::decay_t<decltype(payload)>;
        if constexpr (std::is_same_v<T, ImuSample>) {
          impl_->put(msg.stream, t, toRos(payload, frames.imu_frame));
        } else if constexpr (std::is_same_v<T, GnssFix>) {
          impl_->put(msg.stream, t, toRos(payload, frames.gnss_frame));
        } else if constexpr (std::is_same_v<T, GnssVelocity>) {
          impl_->put(msg.stream, t, toRos(payload, frames.gnss_frame));
        } else if constexpr (std::is_same_v<T, WheelSpeed>) {
          geometry_msgs::TwistStamped m;
          m.header.stamp = rosTime(t);
          m.header.frame_id = frames.base_frame;
          m.twist.linear.x = payload.speed_mps;
          impl_->put(msg.stream, t, m);
        } else {
          impl_->put(msg.stream, t, toRos(*payload));
        }
      },
      msg.payload);
}

void BagWriter::close() {
  if (!impl_->open) return;
  impl_->open = false;
  impl_->bag.close();
}

size_t BagWriter::messagesWritten() const { return impl_->written; }

}  // namespace ins_ndt_fdie
