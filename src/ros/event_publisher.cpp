/** @brief Plugin events -> ROS messages (see event_publisher.h). */
#include "event_publisher.h"

#include <nav_msgs/Odometry.h>
#include <sensor_msgs/NavSatFix.h>

#include <filesystem>
#include <fstream>
#include <iomanip>

namespace ins_ndt_fdie::ros_host {

namespace rc = ros_conversions;

EventPublisher::EventPublisher(ros::NodeHandle& private_nh, EventPublisherOptions options)
    : nh_(private_nh), options_(std::move(options)) {
  // Advertised up front so that subscribers are connected before the first epoch.
  publisherFor<nav_msgs::Odometry>("odometry/" + options_.primary_solution);
  publisherFor<nav_msgs::Odometry>("odometry");
  publisherFor<sensor_msgs::NavSatFix>("fix");
}

void EventPublisher::attach(Pipeline& pipeline) {
  pipeline_ = &pipeline;
  datum_published_ = false;
  last_tf_stamp_ = ros::Time();
  for (const auto& plugin : pipeline.plugins()) observeBegin(*plugin);
}

template <class Message>
ros::Publisher& EventPublisher::publisherFor(const std::string& relative_topic, bool latch) {
  auto it = publishers_.find(relative_topic);
  if (it == publishers_.end())
    it = publishers_
             .emplace(relative_topic,
                      nh_.advertise<Message>(relative_topic, options_.queue_size, latch))
             .first;
  return it->second;
}

template <class Message>
void EventPublisher::publish(const std::string& relative_topic, const Message& m, bool latch) {
  ros::Publisher& p = publisherFor<Message>(relative_topic, latch);
  p.publish(m);
  ++counts_[p.getTopic()];
}

void EventPublisher::OnEvent(const mrpt::system::mrptEvent& e) {
  if (auto* s = e.getAs<NavSolutionEvent>()) return onSolution(s->solution);
  if (auto* s = e.getAs<NavStateEvent>())
    return publish("nav_state/" + s->source, rc::toRos(s->state, s->source, options_.frames));
  if (auto* m = e.getAs<ScanMatchEvent>())
    return publish("scan_match/" + m->source, rc::toRos(m->match, m->source, options_.frames));
  if (auto* d = e.getAs<FdieDecisionEvent>())
    return publish("fdie_decision/" + d->decision.solution,
                   rc::toRos(d->decision, options_.frames));
  if (auto* i = e.getAs<IntegrityEvent>())
    return publish("integrity/" + i->status.solution, rc::toRos(i->status, options_.frames));
}

void EventPublisher::onSolution(const NavSolution& s) {
  const nav_msgs::Odometry odometry = rc::toOdometry(s, options_.frames);
  publish("odometry/" + s.solution, odometry);
  if (s.solution != options_.primary_solution || !pipeline_) return;
  publish("odometry", odometry);  // the primary solution under a fixed name
  primary_latency_s_.push_back((ros::Time::now() - odometry.header.stamp).toSec());
  publishDatumOnce();
  const Datum& datum = pipeline_->context().datum;
  if (datum.isSet()) publish("fix", rc::toNavSatFix(s, datum, options_.frames));
  if (options_.publish_tf) broadcastTf(s);
}

void EventPublisher::broadcastTf(const NavSolution& s) {
  const ros::Time stamp = rc::toRosTime(s.state.t);
  // tf needs increasing stamps per frame pair and an attitude; solutions of the past (RTS at
  // the end of data) are not broadcast.
  if (!s.has_attitude || stamp <= last_tf_stamp_) return;
  last_tf_stamp_ = stamp;
  if (options_.odom_frame.empty())
    return tf_.sendTransform(rc::toTransform(s.state, options_.frames));
  if (!map_to_odom_sent_) {
    geometry_msgs::TransformStamped identity;
    identity.header.stamp = stamp;
    identity.header.frame_id = options_.frames.map;
    identity.child_frame_id = options_.odom_frame;
    identity.transform.rotation.w = 1.0;
    static_tf_.sendTransform(identity);
    map_to_odom_sent_ = true;
  }
  tf_.sendTransform(
      rc::toTransform(s.state, rc::Frames{options_.odom_frame, options_.frames.body}));
}

void EventPublisher::publishDatumOnce() {
  const Datum& datum = pipeline_->context().datum;
  if (datum_published_ || !datum.isSet()) return;
  datum_published_ = true;
  publish("datum", rc::datumToNavSatFix(datum.origin(), options_.frames.map), /*latch=*/true);
  if (options_.output_dir.empty()) return;
  const std::filesystem::path maps = std::filesystem::path(options_.output_dir) / "maps";
  std::filesystem::create_directories(maps);
  std::ofstream out((maps / "map_origin.yaml").string());
  out << "# Datum of the local ENU frame `" << options_.frames.map << "` of this run.\n"
      << std::setprecision(12) << "latitude_deg: " << datum.origin().latitude_deg << "\n"
      << "longitude_deg: " << datum.origin().longitude_deg << "\n"
      << std::setprecision(8) << "height_m: " << datum.origin().height_m << "\n";
}

}  // namespace ins_ndt_fdie::ros_host
