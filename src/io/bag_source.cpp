/** @brief BagSource: sensor messages from a ROS 1 bag through the rosbag storage API. */
#include <ins_ndt_fdie/bag_source.h>

#include "bag_chunk_scanner.h"
#include "bag_file_check.h"
#include "bag_message_decoding.h"
#include "sensor_msg_decoding.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

namespace ins_ndt_fdie {
namespace {

const std::map<std::string, std::vector<std::string>>& acceptedTypesByRole() {
  static const std::map<std::string, std::vector<std::string>> types = {
      {"imu", {"sensor_msgs/Imu"}},
      {"gnss_fix", {"sensor_msgs/NavSatFix"}},
      {"gnss_velocity", {"geometry_msgs/TwistWithCovarianceStamped", "geometry_msgs/TwistStamped"}},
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
    for (const StaticTransform& t : decodeStaticTransforms(*message)) out.push_back(t);
  }
  return out;
}

/** The message as the decoder takes it (its bytes read from the bag once). */
RawBagMessage rawMessage(const rosbag::MessageInstance& m) {
  RawBagMessage raw{m.getTopic(), m.getDataType(), m.getMD5Sum(), m.getTime().toSec(),
                    std::vector<uint8_t>(m.size())};
  ros::serialization::OStream stream(raw.bytes.data(), static_cast<uint32_t>(raw.bytes.size()));
  m.write(stream);
  return raw;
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
  std::unique_ptr<BagChunkScanner> scanner;  ///< a bag cut mid-way: read without the index
  size_t messages_read = 0;

  std::optional<RawBagMessage> readRaw() {
    if (scanner) return scanner->next();
    if (it == view->end()) return std::nullopt;
    RawBagMessage raw = rawMessage(*it);
    ++it;
    return raw;
  }
};

std::vector<BagTopicInfo> BagSource::listTopics(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": bag file does not exist");
  const std::string length_error = bagRecordLengthError(path);
  if (!length_error.empty())
    throw std::runtime_error(path +
                             ": cannot read the bag (truncated or corrupt): " + length_error);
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
  for (auto& [topic, info] : by_topic)
    info.message_count = rosbag::View(bag, rosbag::TopicQuery(topic)).size();
  std::vector<BagTopicInfo> out;
  for (auto& [topic, info] : by_topic) out.push_back(info);
  return out;
}

std::string BagSource::describeTopics(const std::vector<BagTopicInfo>& topics) {
  std::ostringstream s;
  for (const auto& t : topics)
    s << "\n  " << t.topic << " (" << t.datatype << ", " << t.message_count << " msgs)";
  if (topics.empty()) s << "\n  (none)";
  return s.str();
}

BagSource::BagSource(const std::string& path, const TopicMap& topics)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->buffer =
      TimeOrderingBuffer(topics.reorder_window_s, &impl_->stats, topics.max_stamp_jump_s);
  if (std::filesystem::exists(path) && !bagRecordLengthError(path).empty()) {
    // Cut mid-way (or corrupt): the messages before the damage, read chunk by chunk. The types
    // are checked per message; required topics and /tf_static cannot be known in advance.
    impl_->scanner = std::make_unique<BagChunkScanner>(path);
    for (const auto& [role, topic] : topics.topic_by_role) impl_->role_by_topic[topic] = role;
    return;
  }
  const std::vector<BagTopicInfo> available = listTopics(path);
  impl_->bag.open(path, rosbag::bagmode::Read);
  std::map<std::string, std::string> type_by_topic;  // the accepted type when any connection has it
  for (const rosbag::ConnectionInfo* c : rosbag::View(impl_->bag).getConnections()) {
    const auto role = std::find_if(topics.topic_by_role.begin(), topics.topic_by_role.end(),
                                   [c](const auto& r) { return r.second == c->topic; });
    const bool accepted =
        role != topics.topic_by_role.end() && acceptsType(role->first, c->datatype);
    if (accepted || !type_by_topic.count(c->topic)) type_by_topic[c->topic] = c->datatype;
  }
  std::vector<std::string> wanted;
  for (const auto& [role, topic] : topics.topic_by_role) {
    auto found = type_by_topic.find(topic);
    const bool required = std::find(topics.required_roles.begin(), topics.required_roles.end(),
                                    role) != topics.required_roles.end();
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

std::optional<SensorMessage> BagSource::next() {
  while (true) {
    if (auto ready = impl_->buffer.popReady()) return ready;
    std::optional<RawBagMessage> raw;
    try {
      raw = impl_->readRaw();
    } catch (const std::exception& e) {
      throw std::runtime_error(impl_->path + ": the bag could not be read to the end: " + e.what());
    }
    if (!raw) {
      if (auto rest = impl_->buffer.popAny()) return rest;
      if (impl_->scanner && !impl_->scanner->stopReason().empty())
        throw std::runtime_error(
            impl_->path +
            ": the bag could not be read to the end: " + impl_->scanner->stopReason() +
            " (no index; " + std::to_string(impl_->messages_read) + " messages read before it)");
      return std::nullopt;
    }
    ++impl_->messages_read;
    const auto role = impl_->role_by_topic.find(raw->topic);
    if (role != impl_->role_by_topic.end())
      decodeBagMessage(role->second, *raw, impl_->buffer, impl_->stats);
  }
}

std::pair<Time, Time> BagSource::timeSpan() const { return {impl_->begin, impl_->end}; }

const InputStats& BagSource::stats() const { return impl_->stats; }

std::vector<StaticTransform> BagSource::staticTransforms() const {
  return impl_->static_transforms;
}

}  // namespace ins_ndt_fdie
