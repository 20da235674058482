/**
 * @brief The pipeline host nodelet: builds the plugins of a pipeline YAML (the offline
 * runner's file, path in `~pipeline`) by module and class name, feeds them the subscribed
 * sensor topics through the offline runner's checks and reordering (LivePipeline) and
 * publishes their events (EventPublisher) and health (/diagnostics, 1 Hz).
 * Params: ~pipeline, ~output_dir (""), ~map_frame (map), ~base_frame (base_link),
 * ~publish_tf (true), ~odom_frame (odom; "" = tf map -> base_link), ~frames/<role> (the
 * frame_id the role's messages must have, its tf base_frame <- frame expected; "" = any),
 * ~topics/<role> (override the pipeline's topics), ~queue_size (5000),
 * ~time_jump_reset_s (1.0), ~missing_input_timeout_s (5.0), and for a pipeline with a
 * DynamicMap (MapPublisher): ~map/publish_period_s (1.0), ~map/grid_min_height_m (-0.3),
 * ~map/grid_max_height_m (2.0); service ~save_map (ins_ndt_fdie/SaveMap).
 * Service ~finish (std_srvs/Trigger): delivers what is buffered and the end of data (the
 * offline solutions are published then); its message: see finishReport().
 */
#include "event_publisher.h"
#include "input_subscribers.h"
#include "map_publisher.h"

#include <ins_ndt_fdie/input_health.h>
#include <ins_ndt_fdie/live_pipeline.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <std_srvs/Trigger.h>

#include <algorithm>
#include <memory>
#include <sstream>

namespace ins_ndt_fdie::ros_host {

class PipelineNodelet : public nodelet::Nodelet {
 private:
  void onInit() override;
  void onMessage(SensorMessage msg);
  bool onFinish(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response);
  void publishDiagnostics();
  /** Lines "output TOPIC N", "received STREAM N", "skipped STREAM: REASON N", "latency_s ...". */
  std::string finishReport() const;
  PipelineConfig loadConfig(ros::NodeHandle& pnh) const;

  std::unique_ptr<LivePipeline> live_;
  std::unique_ptr<EventPublisher> events_;
  std::unique_ptr<MapPublisher> maps_;
  std::unique_ptr<InputSubscribers> inputs_;
  InputHealth input_health_;
  ros::Publisher diagnostics_;
  ros::ServiceServer finish_;
  ros::WallTimer diagnostics_timer_;
  std::string failure_;  ///< a plugin's exception: the pipeline stopped
};

PipelineConfig PipelineNodelet::loadConfig(ros::NodeHandle& pnh) const {
  std::string path;
  if (!pnh.getParam("pipeline", path))
    throw std::runtime_error(pnh.resolveName("pipeline") + " (the pipeline YAML's path) is not set");
  PipelineConfig config = PipelineConfig::fromFile(path);
  for (auto& [role, topic] : config.topics.topic_by_role) {
    std::string override_topic;
    if (pnh.getParam("topics/" + role, override_topic) && !override_topic.empty())
      topic = override_topic;
  }
  return config;
}

void PipelineNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  const PipelineConfig config = loadConfig(pnh);
  EventPublisherOptions options;
  options.frames.map = pnh.param<std::string>("map_frame", "map");
  options.frames.body = pnh.param<std::string>("base_frame", "base_link");
  options.publish_tf = pnh.param("publish_tf", true);
  options.odom_frame = pnh.param<std::string>("odom_frame", options.odom_frame);
  options.output_dir = pnh.param<std::string>("output_dir", "");
  options.primary_solution = config.primary_solution;
  events_ = std::make_unique<EventPublisher>(pnh, options);
  live_ = std::make_unique<LivePipeline>(config, options.output_dir,
                                         pnh.param("time_jump_reset_s", 1.0));
  MapPublisherOptions map_options;
  map_options.publish_period_s = pnh.param("map/publish_period_s", map_options.publish_period_s);
  map_options.grid_min_height_m = pnh.param("map/grid_min_height_m", map_options.grid_min_height_m);
  map_options.grid_max_height_m = pnh.param("map/grid_max_height_m", map_options.grid_max_height_m);
  map_options.output_dir = options.output_dir;
  maps_ = std::make_unique<MapPublisher>(pnh, map_options, [this] { return live_->pipeline(); });
  live_->onPipelineCreated([this](Pipeline& p) {
    events_->attach(p);
    maps_->attach(p);
    input_health_.pipelineCreated();
  });
  input_health_.configure(config.topics, pnh.param("missing_input_timeout_s", 5.0));
  for (const auto& [role, topic] : config.topics.topic_by_role) {
    const std::string frame = pnh.param<std::string>("frames/" + role, "");
    if (!frame.empty()) input_health_.expectFrame(topic, frame, options.frames.body);
  }
  diagnostics_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  finish_ = pnh.advertiseService("finish", &PipelineNodelet::onFinish, this);
  diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(1.0),
                                          [this](const ros::WallTimerEvent&) { publishDiagnostics(); });
  inputs_ = std::make_unique<InputSubscribers>(
      nh, config.topics.topic_by_role, static_cast<uint32_t>(pnh.param("queue_size", 5000)),
      input_health_.decodeStats(),
      [this](const std::string& topic, Time t, const std::string& frame) {
        input_health_.received(topic, t);
        return frame.empty() || input_health_.acceptFrame(topic, frame);
      },
      [this](SensorMessage m) { onMessage(std::move(m)); },
      [this](const std::vector<StaticTransform>& t) {
        input_health_.transformsReceived(t);
        live_->addStaticTransforms(t);
      });
  NODELET_INFO("pipeline '%s' (%s): %zu plugins, primary solution '%s'", config.name.c_str(),
               config.path.c_str(), config.plugins.size(), config.primary_solution.c_str());
}

void PipelineNodelet::onMessage(SensorMessage msg) {
  if (!failure_.empty()) return;
  const std::string stream = msg.stream;
  try {
    if (!live_->push(std::move(msg)))
      NODELET_WARN("%s: time jumped backwards by more than the reset threshold: plugins restarted",
                   stream.c_str());
    maps_->update();
  } catch (const std::exception& e) {
    failure_ = e.what();
    NODELET_ERROR("pipeline stopped: %s", e.what());
  }
  const std::string skip = input_health_.newSkip(live_->stats());
  if (!skip.empty()) NODELET_WARN_THROTTLE(5.0, "input skipped: %s (see /diagnostics)", skip.c_str());
  const std::string no_tf = input_health_.missingTransform(stream);
  if (!no_tf.empty())
    NODELET_WARN_THROTTLE(10.0, "%s: the plugins use their params' mounting (see /diagnostics)",
                          no_tf.c_str());
}

bool PipelineNodelet::onFinish(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
  try {
    if (failure_.empty()) {
      live_->finish();
      maps_->update(/*force=*/true);  // the map at the last scan, latched
    }
  } catch (const std::exception& e) {
    failure_ = e.what();
  }
  response.success = failure_.empty();
  response.message = failure_.empty() ? finishReport() : "pipeline failed: " + failure_;
  publishDiagnostics();
  return true;
}

std::string PipelineNodelet::finishReport() const {
  std::ostringstream s;
  for (const auto* counts : {&events_->counts(), &maps_->counts()})
    for (const auto& [topic, count] : *counts) s << "output " << topic << " " << count << "\n";
  const HealthReport inputs = input_health_.report(live_->stats());
  for (const auto& [key, value] : inputs.values) s << key << " " << value << "\n";
  std::vector<double> latency = events_->primaryLatencies();
  if (!latency.empty()) {
    std::sort(latency.begin(), latency.end());
    s << "latency_s median " << latency[latency.size() / 2] << " p95 "
      << latency[latency.size() * 95 / 100] << " max " << latency.back() << "\n";
  }
  return s.str();
}

void PipelineNodelet::publishDiagnostics() {
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  const std::string host = getName();
  array.status.push_back(ros_conversions::toRos(input_health_.report(live_->stats()), host + ": inputs", host));
  if (!failure_.empty()) {
    HealthReport failed{HealthLevel::kError, "pipeline stopped: " + failure_, {}};
    array.status.push_back(ros_conversions::toRos(failed, host + ": pipeline", host));
  }
  if (const Pipeline* p = live_->pipeline())
    for (const auto& plugin : p->plugins())
      array.status.push_back(ros_conversions::toRos(plugin->health(), host + ": " + plugin->name(), host));
  diagnostics_.publish(array);
}

}  // namespace ins_ndt_fdie::ros_host

PLUGINLIB_EXPORT_CLASS(ins_ndt_fdie::ros_host::PipelineNodelet, nodelet::Nodelet)
