/** @brief ROS input topics -> SensorMessage (the bag reader's decoding). */
#include "input_subscribers.h"

#include "sensor_msg_decoding.h"

#include <cmath>

namespace ins_ndt_fdie::ros_host {
namespace {

/** nh.subscribe with a callable (boost::function spelled out: lambdas are ambiguous there). */
template <class M, class F>
ros::Subscriber subscribeTo(ros::NodeHandle& nh, const std::string& topic, uint32_t queue_size,
                            F callback) {
  const boost::function<void(const boost::shared_ptr<const M>&)> f = callback;
  return nh.subscribe<M>(topic, queue_size, f, ros::VoidConstPtr(),
                         ros::TransportHints().tcpNoDelay());
}

}  // namespace

InputSubscribers::InputSubscribers(ros::NodeHandle& nh,
                                   const std::map<std::string, std::string>& topic_by_role,
                                   uint32_t queue_size, InputStats& decode_stats,
                                   ArrivalSink arrival, MessageSink sink,
                                   TransformSink static_transforms)
    : stats_(decode_stats),
      arrival_(std::move(arrival)),
      sink_(std::move(sink)),
      transforms_(std::move(static_transforms)) {
  for (const auto& [role, topic] : topic_by_role) subscribe(nh, role, topic, queue_size);
  subscribers_.push_back(subscribeTo<tf2_msgs::TFMessage>(
      nh, "/tf_static", 100,
      [this](const tf2_msgs::TFMessage::ConstPtr& m) { transforms_(decodeStaticTransforms(*m)); }));
}

void InputSubscribers::subscribe(ros::NodeHandle& nh, const std::string& role,
                                 const std::string& topic, uint32_t queue_size) {
  if (role == "imu") {
    subscribers_.push_back(subscribeTo<sensor_msgs::Imu>(
        nh, topic, queue_size, [this, topic](const sensor_msgs::Imu::ConstPtr& m) {
          if (arrival_(topic, m->header.stamp.toSec(), m->header.frame_id))
            sink_({topic, decodeImu(*m)});
        }));
  } else if (role == "gnss_fix") {
    subscribers_.push_back(subscribeTo<sensor_msgs::NavSatFix>(
        nh, topic, queue_size, [this, topic](const sensor_msgs::NavSatFix::ConstPtr& m) {
          if (!arrival_(topic, m->header.stamp.toSec(), m->header.frame_id)) return;
          if (auto fix = decodeFix(*m, topic, stats_)) sink_({topic, *fix});
        }));
  } else if (role == "gnss_velocity" || role == "wheel_speed") {
    subscribers_.push_back(subscribeTo<topic_tools::ShapeShifter>(
        nh, topic, queue_size, [this, role, topic](const topic_tools::ShapeShifter::ConstPtr& m) {
          onVelocity(role, topic, m);
        }));
  } else if (role == "lidar") {
    subscribers_.push_back(subscribeTo<sensor_msgs::PointCloud2>(
        nh, topic, queue_size, [this, topic](const sensor_msgs::PointCloud2::ConstPtr& m) {
          if (!arrival_(topic, m->header.stamp.toSec(), m->header.frame_id)) return;
          if (auto scan = decodeScan(*m, topic, stats_)) sink_({topic, std::move(scan)});
        }));
  } else {
    throw std::invalid_argument("input role '" + role + "' is not known");
  }
}

void InputSubscribers::onVelocity(const std::string& role, const std::string& topic,
                                  const topic_tools::ShapeShifter::ConstPtr& m) {
  GnssVelocity v;
  arrival_(topic, NAN, "");  // stamp and frame are known once decoded (frame not checked)
  if (m->getDataType() == "geometry_msgs/TwistWithCovarianceStamped") {
    v = decodeVelocity(*m->instantiate<geometry_msgs::TwistWithCovarianceStamped>());
  } else if (m->getDataType() == "geometry_msgs/TwistStamped") {
    v = decodeVelocity(*m->instantiate<geometry_msgs::TwistStamped>());
  } else {
    stats_.countSkip(topic, "wrong_type_" + m->getDataType());
    return;
  }
  if (role == "gnss_velocity") return sink_({topic, v});
  sink_({topic, wheelSpeedFrom(v)});
}

}  // namespace ins_ndt_fdie::ros_host
