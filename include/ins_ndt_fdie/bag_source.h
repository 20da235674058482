/** @brief Reads sensor messages from a ROS 1 bag with the rosbag storage API (no master needed). */
#pragma once

#include <ins_ndt_fdie/sensor_source.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace ins_ndt_fdie {

/** A bag topic and its message type. */
struct BagTopicInfo {
  std::string topic;
  std::string datatype;
  size_t message_count = 0;
};

/**
 * Sensor messages of a bag, in stamp order (header stamps, re-sorted within the topic map's
 * window). Role -> accepted types: imu: sensor_msgs/Imu; gnss_fix: sensor_msgs/NavSatFix;
 * gnss_velocity: geometry_msgs/TwistWithCovarianceStamped or TwistStamped (linear.x east,
 * linear.y north, linear.z up); wheel_speed: geometry_msgs/TwistStamped (linear.x forward);
 * lidar: sensor_msgs/PointCloud2 (x y z [intensity] [ring] [time]).
 * Constructor errors (std::runtime_error): missing or unreadable bag, a required role whose
 * topic is absent (the message lists the bag's topics), a topic of the wrong type.
 */
class BagSource : public SensorSource {
 public:
  BagSource(const std::string& path, const TopicMap& topics);
  ~BagSource() override;

  std::optional<SensorMessage> next() override;
  std::pair<Time, Time> timeSpan() const override;
  const InputStats& stats() const override;
  /** The transforms of the bag's /tf_static (tf2_msgs/TFMessage), if it has that topic. */
  std::vector<StaticTransform> staticTransforms() const override;

  /** Topics of the bag; throws std::runtime_error on a missing or unreadable bag. */
  static std::vector<BagTopicInfo> listTopics(const std::string& path);
  /** "topic (type, N msgs)" lines for error messages. */
  static std::string describeTopics(const std::vector<BagTopicInfo>& topics);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ins_ndt_fdie
