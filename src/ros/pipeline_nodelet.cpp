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
#include "host_params.h"

#include <ins_ndt_fdie/input_health.h>
#include <ins_ndt_fdie/live_pipeline.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <std_srvs/Trigger.h>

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

void PipelineNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  const PipelineConfig config = loadPipelineConfig(pnh);
  const EventPublisherOptions options = eventPublisherOptions(pnh, config);
  events_ = std::make_unique<EventPublisher>(pnh, options);
  live_ = std::make_unique<LivePipeline>(config, options.output_dir,
                                         pnh.param("time_jump_reset_s", 1.0));
  maps_ = std::make_unique<MapPublisher>(pnh, mapPublisherOptions(pnh, options.output_dir),
                                         [this] { return live_->pipeline(); });
  live_->onPipelineCreated([this](Pipeline& p) {
    events_->attach(p);
    maps_->attach(p);
    input_health_.pipelineCreated();
  });
  inputs_ = subscribeCheckedInputs(
      nh, pnh, config, options.frames.body, input_health_,
      [this](SensorMessage m) { onMessage(std::move(m)); },
      [this](const std::vector<StaticTransform>& t) { live_->addStaticTransforms(t); });
  diagnostics_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  finish_ = pnh.advertiseService("finish", &PipelineNodelet::onFinish, this);
  diagnostics_timer_ = nh.createWallTimer(
      ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { publishDiagnostics(); });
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
  if (!skip.empty())
    NODELET_WARN_THROTTLE(5.0, "input skipped: %s (see /diagnostics)", skip.c_str());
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
  writeOutputCounts(s, *events_, maps_.get());
  const HealthReport inputs = input_health_.report(live_->stats());
  for (const auto& [key, value] : inputs.values) s << key << " " << value << "\n";
  s << "restarts " << live_->restarts() << "\n";
  writeLatency(s, *events_);
  return s.str();
}

void PipelineNodelet::publishDiagnostics() {
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  const std::string host = getName();
  array.status.push_back(
      ros_conversions::toRos(input_health_.report(live_->stats()), host + ": inputs", host));
  if (!failure_.empty()) {
    HealthReport failed{HealthLevel::kError, "pipeline stopped: " + failure_, {}};
    array.status.push_back(ros_conversions::toRos(failed, host + ": pipeline", host));
  }
  if (const Pipeline* p = live_->pipeline())
    for (const auto& plugin : p->plugins())
      array.status.push_back(
          ros_conversions::toRos(plugin->health(), host + ": " + plugin->name(), host));
  diagnostics_.publish(array);
}

}  // namespace ins_ndt_fdie::ros_host

PLUGINLIB_EXPORT_CLASS(ins_ndt_fdie::ros_host::PipelineNodelet, nodelet::Nodelet)
