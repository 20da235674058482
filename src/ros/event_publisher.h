/**
 * @brief Publishes the plugins' events as ROS messages (REP-103/105): per solution
 * `~odometry/<solution>` (nav_msgs/Odometry), for the primary solution also `~odometry`, the tf
 * (REP-105: map -> odom latched on /tf_static as the identity and odom -> body the primary
 * pose, since no pipeline has a separate continuous odometry; or map -> body when odom_frame is
 * "", never both), `~fix` (NavSatFix), the datum latched on `~datum` (and maps/map_origin.yaml when
 * an output folder is given), `~nav_state/<source>`, `~scan_match/<source>`,
 * `~fdie_decision/<solution>` and `~integrity/<solution>`. Counts every message per topic (for
 * diagnostics and topics.txt).
 *
 * Extension point: an event type a plugin adds (the dynamic map's octree) gets one branch in
 * OnEvent() and one conversion in conversions.h, e.g. latched `octomap_binary`/`octomap_full`
 * from toBinaryOctomap()/toFullOctomap() (octomap_conversions.h).
 */
#pragma once

#include "conversions.h"

#include <ins_ndt_fdie/pipeline.h>

#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <map>
#include <string>
#include <vector>

namespace ins_ndt_fdie::ros_host {

struct EventPublisherOptions {
  ros_conversions::Frames frames;
  std::string primary_solution;
  bool publish_tf = true;
  std::string odom_frame = "odom";  ///< "" = tf map -> body instead of map -> odom -> body
  std::string output_dir;           ///< "" = no files
  uint32_t queue_size = 1000;
};

class EventPublisher : public mrpt::system::CObserver {
 public:
  EventPublisher(ros::NodeHandle& private_nh, EventPublisherOptions options);

  /** Starts publishing the events of every plugin of `pipeline`. */
  void attach(Pipeline& pipeline);
  /** Messages published per resolved topic name. */
  const std::map<std::string, size_t>& counts() const { return counts_; }
  /** [s] of the ROS clock from each primary epoch's stamp to its publication. */
  const std::vector<double>& primaryLatencies() const { return primary_latency_s_; }

 protected:
  void OnEvent(const mrpt::system::mrptEvent& e) override;

 private:
  template <class Message>
  ros::Publisher& publisherFor(const std::string& relative_topic, bool latch = false);
  template <class Message>
  void publish(const std::string& relative_topic, const Message& m, bool latch = false);
  void onSolution(const NavSolution& s);
  void publishDatumOnce();
  void broadcastTf(const NavSolution& s);

  ros::NodeHandle nh_;
  EventPublisherOptions options_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  bool map_to_odom_sent_ = false;
  std::map<std::string, ros::Publisher> publishers_;
  std::map<std::string, size_t> counts_;
  const Pipeline* pipeline_ = nullptr;
  bool datum_published_ = false;
  ros::Time last_tf_stamp_;
  std::vector<double> primary_latency_s_;
};

}  // namespace ins_ndt_fdie::ros_host
