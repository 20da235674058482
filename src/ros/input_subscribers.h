/**
 * @brief Subscribes to the pipeline's input roles (imu, gnss_fix, gnss_velocity, wheel_speed,
 * lidar) and to /tf_static, decodes each message exactly as the bag reader does
 * (sensor_msg_decoding.h) and hands it on. Velocity roles accept TwistWithCovarianceStamped and
 * TwistStamped, as the bag reader does.
 */
#pragma once

#include <ins_ndt_fdie/sensor_source.h>

#include <ros/ros.h>
#include <topic_tools/shape_shifter.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace ins_ndt_fdie::ros_host {

class InputSubscribers {
 public:
  using MessageSink = std::function<void(SensorMessage)>;
  using TransformSink = std::function<void(const std::vector<StaticTransform>&)>;
  /** Every message as it arrives, before decoding (topic, header stamp, header frame_id; ""
   *  when not known before decoding); false: drop it (the sink counted why). */
  using ArrivalSink = std::function<bool(const std::string&, Time, const std::string&)>;

  /** topic_by_role: the pipeline's topics (overridden by the host's params). */
  InputSubscribers(ros::NodeHandle& nh, const std::map<std::string, std::string>& topic_by_role,
                   uint32_t queue_size, InputStats& decode_stats, ArrivalSink arrival,
                   MessageSink sink, TransformSink static_transforms);

 private:
  void subscribe(ros::NodeHandle& nh, const std::string& role, const std::string& topic,
                 uint32_t queue_size);
  void onVelocity(const std::string& role, const std::string& topic,
                  const topic_tools::ShapeShifter::ConstPtr& m);

  InputStats& stats_;
  ArrivalSink arrival_;
  MessageSink sink_;
  TransformSink transforms_;
  std::vector<ros::Subscriber> subscribers_;
};

}  // namespace ins_ndt_fdie::ros_host
