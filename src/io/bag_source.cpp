/** @brief BagSource: sensor messages from a ROS 1 bag through the rosbag storage API. */
#include <ins_ndt_fdie/bag_source.h>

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
      {"gnss_velocity",
       {"geometry_msgs/TwistWithCovarianceStamped", "geometry_msgs/TwistStamped"}},
      {"wheel_speed", {"geometry_msgs/TwistStamped", "geometry_msgs/TwistWithCovarianceStamped"}},
      {"lidar", {"sensor_msgs/PointCloud2"}},
  };
  return types;
}

std::vector<StaticTransform> readStaticTransforms(rosbag::Bag& bag) {
  std::vector<StaticTransform> out;
  rosbag::View view(bag, rosbag::TopicQuery("/tf_static"));
  for (const rosbag::MessageInstance& m : view) {
    auto message = m.instantiate<tf2_msgs::TFMessage>();
    if (!message) continue;
    for (const StaticTransform& t : decodeStaticTransforms(*message)) out.push_back(t);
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
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read the bag (truncated or not a bag?): " + e.what());
  }
  std::map<std::string, BagTopicInfo> by_topic;
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) {
    by_topic[c->topic].topic = c->topic;
    by_topic[c->topic].datatype = c->datatype;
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
  impl_->buffer = TimeOrderingBuffer(topics.reorder_window_s, &impl_->stats);
  const std::vector<BagTopicInfo> available = listTopics(path);
  std::map<std::string, std::string> type_by_topic;
  for (const auto& t : available) type_by_topic[t.topic] = t.datatype;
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
    const auto& accepted = acceptedTypesByRole().at(role);
    if (std::find(accepted.begin(), accepted.end(), found->second) == accepted.end())
      throw std::runtime_error(path + ": topic '" + topic + "' has type " + found->second +
                               ", but role '" + role + "' needs " + accepted.front());
    impl_->role_by_topic[topic] = role;
    wanted.push_back(topic);
  }
  impl_->bag.open(path, rosbag::bagmode::Read);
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

void BagSource::Impl::decode(const rosbag::MessageInstance& m) {
  const std::string& topic = m.getTopic();
  const std::string& role = role_by_topic.at(topic);
  const std::string& type = m.getDataType();
  if (role == "imu") {
    buffer.push({topic, decodeImu(*m.instantiate<sensor_msgs::Imu>())});
  } else if (role == "gnss_fix") {
    if (auto fix = decodeFix(*m.instantiate<sensor_msgs::NavSatFix>(), topic, stats))
      buffer.push({topic, *fix});
  } else if (role == "gnss_velocity" || role == "wheel_speed") {
    const GnssVelocity v =
        type == "geometry_msgs/TwistWithCovarianceStamped"
            ? decodeVelocity(*m.instantiate<geometry_msgs::TwistWithCovarianceStamped>())
            : decodeVelocity(*m.instantiate<geometry_msgs::TwistStamped>());
    if (role == "gnss_velocity") return buffer.push({topic, v});
    buffer.push({topic, wheelSpeedFrom(v)});
  } else if (role == "lidar") {
    if (auto scan = decodeScan(*m.instantiate<sensor_msgs::PointCloud2>(), topic, stats))
      buffer.push({topic, std::move(scan)});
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
