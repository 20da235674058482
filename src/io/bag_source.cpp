/** @brief BagSource: sensor messages from a ROS 1 bag through the rosbag storage API. */
#include <ins_ndt_fdie/bag_source.h>

#include "bag_file_check.h"
#include "pointcloud2_decoding.h"
#include "ros_message_bounds.h"
#include "ros_message_decoding.h"

#include <geometry_msgs/TwistStamped.h>
#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <type_traits>

namespace ins_ndt_fdie {
namespace {

const std::map<std::string, std::vector<std::string>>& acceptedTypesByRole() {
  static const std::map<std::string, std::vector<std::string>> types = {
      {"imu", {"sensor_msgs/Imu"}},
      {"gnss_fix", {"sensor_msgs/NavSatFix"}},
      {"gnss_velocity",
       {"geometry_msgs/TwistWithCovarianceStamped", "geometry_msgs/TwistStamped"}},
      {"wheel_speed", {"geometry_msgs/TwistStamped", "geometry_msgs/TwistWithCovarianceStamped"}},
      {"lidar", {"sensor_msgs/PointCloud2"}},
  };
  return types;
}

bool acceptsType(const std::string& role, const std::string& datatype) {
  const auto types = acceptedTypesByRole().find(role);
  return types != acceptedTypesByRole().end() &&
         std::find(types->second.begin(), types->second.end(), datatype) != types->second.end();
}

std::vector<StaticTransform> readStaticTransforms(rosbag::Bag& bag) {
  std::vector<StaticTransform> out;
  rosbag::View view(bag, rosbag::TopicQuery("/tf_static"));
  for (const rosbag::MessageInstance& m : view) {
    boost::shared_ptr<tf2_msgs::TFMessage> message;
    try {
      message = m.instantiate<tf2_msgs::TFMessage>();
    } catch (const ros::serialization::StreamOverrunException&) {
      continue;  // a message of another type on /tf_static: its transforms are unknown
    }
    if (!message) continue;
    for (const auto& t : message->transforms) {
      StaticTransform s;
      s.parent = t.header.frame_id, s.child = t.child_frame_id;
      const auto& r = t.transform.rotation;
      s.parent_from_child.linear() = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
      s.parent_from_child.translation() = Eigen::Vector3d(
          t.transform.translation.x, t.transform.translation.y, t.transform.translation.z);
      out.push_back(s);
    }
  }
  return out;
}

}  // namespace

struct BagSource::Impl {
  rosbag::Bag bag;
  std::unique_ptr<rosbag::View> view;
  rosbag::View::iterator it;
  std::map<std::string, std::string> role_by_topic;
  InputStats stats;
  TimeOrderingBuffer buffer{0.5, &stats};
  Time begin = NAN, end = NAN;
  std::string path;
  std::vector<StaticTransform> static_transforms;

  void decode(const rosbag::MessageInstance& m);
};

std::vector<BagTopicInfo> BagSource::listTopics(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": bag file does not exist");
  const std::string length_error = bagRecordLengthError(path);
  if (!length_error.empty())
    throw std::runtime_error(path + ": cannot read the bag (truncated or corrupt): " +
                             length_error);
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read the bag (truncated or not a bag?): " + e.what());
  }
  std::map<std::string, BagTopicInfo> by_topic;
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) {
    BagTopicInfo& info = by_topic[c->topic];
    info.topic = c->topic;
    if (info.datatype.empty()) {
      info.datatype = c->datatype;
    } else if (info.datatype.find(c->datatype) == std::string::npos) {
      info.datatype += " + " + c->datatype;  // a topic written with messages of two types
    }
  }
  for (auto& [topic, info] : by_topic) info.message_count = rosbag::View(bag, rosbag::TopicQuery(topic)).size();
  std::vector<BagTopicInfo> out;
  for (auto& [topic, info] : by_topic) out.push_back(info);
  return out;
}

std::string BagSource::describeTopics(const std::vector<BagTopicInfo>& topics) {
  std::ostringstream s;
  for (const auto& t : topics) s << "\n  " << t.topic << " (" << t.datatype << ", " << t.message_count << " msgs)";
  if (topics.empty()) s << "\n  (none)";
  return s.str();
}

BagSource::BagSource(const std::string& path, const TopicMap& topics) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->buffer = TimeOrderingBuffer(topics.reorder_window_s, &impl_->stats, topics.max_stamp_jump_s);
  const std::vector<BagTopicInfo> available = listTopics(path);
  impl_->bag.open(path, rosbag::bagmode::Read);
  std::map<std::string, std::string> type_by_topic;  // the accepted type when any connection has it
  for (const rosbag::ConnectionInfo* c : rosbag::View(impl_->bag).getConnections()) {
    const auto role = std::find_if(topics.topic_by_role.begin(), topics.topic_by_role.end(),
                                   [c](const auto& r) { return r.second == c->topic; });
    const bool accepted = role != topics.topic_by_role.end() &&
                          acceptsType(role->first, c->datatype);
    if (accepted || !type_by_topic.count(c->topic)) type_by_topic[c->topic] = c->datatype;
  }
  std::vector<std::string> wanted;
  for (const auto& [role, topic] : topics.topic_by_role) {
    auto found = type_by_topic.find(topic);
    const bool required =
        std::find(topics.required_roles.begin(), topics.required_roles.end(), role) != topics.required_roles.end();
    if (found == type_by_topic.end()) {
      if (required)
        throw std::runtime_error(path + ": required topic '" + topic + "' (" + role +
                                 ") is not in the bag; the bag has:" + describeTopics(available));
      continue;
    }
    if (!acceptsType(role, found->second))
      throw std::runtime_error(path + ": topic '" + topic + "' has type " + found->second +
                               ", but role '" + role + "' needs " +
                               acceptedTypesByRole().at(role).front());
    impl_->role_by_topic[topic] = role;
    wanted.push_back(topic);
  }
  if (type_by_topic.count("/tf_static") && type_by_topic["/tf_static"] == "tf2_msgs/TFMessage")
    impl_->static_transforms = readStaticTransforms(impl_->bag);
  impl_->view = std::make_unique<rosbag::View>(impl_->bag, rosbag::TopicQuery(wanted));
  impl_->it = impl_->view->begin();
  if (impl_->view->size() > 0) {
    impl_->begin = impl_->view->getBeginTime().toSec();
    impl_->end = impl_->view->getEndTime().toSec();
  }
}

BagSource::~BagSource() = default;

/** The bytes of the message (read from the bag once). */
std::vector<uint8_t> serializedBytes(const rosbag::MessageInstance& m) {
  std::vector<uint8_t> bytes(m.size());
  ros::serialization::OStream stream(bytes.data(), static_cast<uint32_t>(bytes.size()));
  m.write(stream);
  return bytes;
}

/** The length checks that fit each type (see ros_message_bounds.h). */
template <class T>
bool lengthsFit(const std::vector<uint8_t>& bytes) {
  if constexpr (std::is_same_v<T, sensor_msgs::PointCloud2>) {
    return pointCloud2LengthsFit(bytes.data(), bytes.size());
  } else {
    return headerLengthFits(bytes.data(), bytes.size());
  }
}

/**
 * The message as T; nullptr (and a counted skip) when its connection has another type or its
 * bytes do not deserialize as T (a message of another type written under T's connection, a
 * corrupt length). Errors of the bag itself (a broken chunk) are not caught here: they end the
 * reading.
 */
template <class T>
boost::shared_ptr<T> instantiateOrSkip(const rosbag::MessageInstance& m, InputStats& stats) {
  if (!m.isType<T>()) {
    stats.countSkip(m.getTopic(), "wrong_message_type");
    return nullptr;
  }
  std::vector<uint8_t> bytes = serializedBytes(m);
  auto message = boost::make_shared<T>();
  try {
    if (!lengthsFit<T>(bytes)) throw ros::serialization::StreamOverrunException("length prefix");
    ros::serialization::IStream stream(bytes.data(), static_cast<uint32_t>(bytes.size()));
    ros::serialization::deserialize(stream, *message);
  } catch (const ros::serialization::StreamOverrunException&) {
    stats.countSkip(m.getTopic(), "undecodable_message");
    return nullptr;
  }
  return message;
}

void BagSource::Impl::decode(const rosbag::MessageInstance& m) {
  const std::string& topic = m.getTopic();
  const std::string& role = role_by_topic.at(topic);
  const std::string& type = m.getDataType();
  if (role == "imu") {
    if (auto msg = instantiateOrSkip<sensor_msgs::Imu>(m, stats))
      buffer.push({topic, decodeImu(*msg)});
  } else if (role == "gnss_fix") {
    auto msg = instantiateOrSkip<sensor_msgs::NavSatFix>(m, stats);
    if (!msg) return;
    const GnssFix fix = decodeFix(*msg);
    if (!fix.isValid()) return stats.countSkip(topic, skip_reason::kNoFixStatus);
    buffer.push({topic, fix});
  } else if (role == "gnss_velocity" || role == "wheel_speed") {
    GnssVelocity v;
    Time t;
    if (type == "geometry_msgs/TwistWithCovarianceStamped") {
      auto msg = instantiateOrSkip<geometry_msgs::TwistWithCovarianceStamped>(m, stats);
      if (!msg) return;
      v = decodeVelocity(msg->twist.twist, msg->twist.covariance.data());
      t = msg->header.stamp.toSec();
    } else {
      auto msg = instantiateOrSkip<geometry_msgs::TwistStamped>(m, stats);
      if (!msg) return;
      v = decodeVelocity(msg->twist, nullptr);
      t = msg->header.stamp.toSec();
    }
    v.t = t;
    if (role == "gnss_velocity") return buffer.push({topic, v});
    WheelSpeed w;
    w.t = t;
    w.speed_mps = v.velocity_enu_mps.x();  // linear.x = forward speed
    buffer.push({topic, w});
  } else if (role == "lidar") {
    auto msg = instantiateOrSkip<sensor_msgs::PointCloud2>(m, stats);
    if (!msg) return;
    PointCloud2Decoding d = decodePointCloud2(*msg);
    if (!d.error.empty()) return stats.countSkip(topic, skip_reason::kUndecodableScan);
    if (d.non_finite_points)
      stats.countSkip(topic, skip_reason::kNonFinitePoint, d.non_finite_points);
    if (!d.has_time_field) stats.countSkip(topic, skip_reason::kNoPointTime);
    if (d.scan.points.empty()) return stats.countSkip(topic, skip_reason::kEmptyScan);
    buffer.push({topic, std::make_shared<const LidarScan>(std::move(d.scan))});
  }
}

std::optional<SensorMessage> BagSource::next() {
  while (true) {
    if (auto ready = impl_->buffer.popReady()) return ready;
    if (impl_->it == impl_->view->end()) return impl_->buffer.popAny();
    try {
      impl_->decode(*impl_->it);
      ++impl_->it;
    } catch (const std::exception& e) {
      throw std::runtime_error(impl_->path + ": the bag could not be read to the end: " + e.what());
    }
  }
}

std::pair<Time, Time> BagSource::timeSpan() const { return {impl_->begin, impl_->end}; }

const InputStats& BagSource::stats() const { return impl_->stats; }

std::vector<StaticTransform> BagSource::staticTransforms() const { return impl_->static_transforms; }

}  // namespace ins_ndt_fdie
