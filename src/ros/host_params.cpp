/** @brief The pipeline hosts' shared parameters and input subscription (host_params.h). */
#include "host_params.h"

#include <algorithm>
#include <stdexcept>

namespace ins_ndt_fdie::ros_host {

PipelineConfig loadPipelineConfig(ros::NodeHandle& pnh) {
  std::string path;
  if (!pnh.getParam("pipeline", path))
    throw std::runtime_error(pnh.resolveName("pipeline") +
                             " (the pipeline YAML's path) is not set");
  PipelineConfig config = PipelineConfig::fromFile(path);
  for (auto& [role, topic] : config.topics.topic_by_role) {
    std::string override_topic;
    if (pnh.getParam("topics/" + role, override_topic) && !override_topic.empty())
      topic = override_topic;
  }
  return config;
}

EventPublisherOptions eventPublisherOptions(ros::NodeHandle& pnh, const PipelineConfig& config) {
  EventPublisherOptions options;
  options.frames.map = pnh.param<std::string>("map_frame", "map");
  options.frames.body = pnh.param<std::string>("base_frame", "base_link");
  options.publish_tf = pnh.param("publish_tf", true);
  options.odom_frame = pnh.param<std::string>("odom_frame", options.odom_frame);
  options.output_dir = pnh.param<std::string>("output_dir", "");
  options.primary_solution = config.primary_solution;
  return options;
}

MapPublisherOptions mapPublisherOptions(ros::NodeHandle& pnh, const std::string& output_dir) {
  MapPublisherOptions o;
  o.publish_period_s = pnh.param("map/publish_period_s", o.publish_period_s);
  o.grid_min_height_m = pnh.param("map/grid_min_height_m", o.grid_min_height_m);
  o.grid_max_height_m = pnh.param("map/grid_max_height_m", o.grid_max_height_m);
  o.output_dir = output_dir;
  return o;
}

bool hostsClass(const PipelineConfig& config, const std::vector<std::string>& hosted,
                const std::string& class_name) {
  for (const auto& spec : config.plugins)
    if (spec.class_name == class_name &&
        std::find(hosted.begin(), hosted.end(), spec.name) != hosted.end())
      return true;
  return false;
}

std::unique_ptr<InputSubscribers> subscribeCheckedInputs(
    ros::NodeHandle& nh, ros::NodeHandle& pnh, const PipelineConfig& config,
    const std::string& base_frame, InputHealth& health, InputSubscribers::MessageSink sink,
    InputSubscribers::TransformSink static_transforms) {
  health.configure(config.topics, pnh.param("missing_input_timeout_s", 5.0));
  for (const auto& [role, topic] : config.topics.topic_by_role) {
    const std::string frame = pnh.param<std::string>("frames/" + role, "");
    if (!frame.empty()) health.expectFrame(topic, frame, base_frame);
  }
  return std::make_unique<InputSubscribers>(
      nh, config.topics.topic_by_role, static_cast<uint32_t>(pnh.param("queue_size", 5000)),
      health.decodeStats(),
      [&health](const std::string& topic, Time t, const std::string& frame) {
        health.received(topic, t);
        return frame.empty() || health.acceptFrame(topic, frame);
      },
      std::move(sink),
      [&health,
       static_transforms = std::move(static_transforms)](const std::vector<StaticTransform>& t) {
        health.transformsReceived(t);
        static_transforms(t);
      });
}

void writeOutputCounts(std::ostream& out, const EventPublisher& events, const MapPublisher* maps) {
  for (const auto& [topic, count] : events.counts())
    out << "output " << topic << " " << count << "\n";
  if (maps)
    for (const auto& [topic, count] : maps->counts())
      out << "output " << topic << " " << count << "\n";
}

void writeLatency(std::ostream& out, const EventPublisher& events) {
  std::vector<double> latency = events.primaryLatencies();
  if (latency.empty()) return;
  std::sort(latency.begin(), latency.end());
  out << "latency_s median " << latency[latency.size() / 2] << " p95 "
      << latency[latency.size() * 95 / 100] << " max " << latency.back() << "\n";
}

}  // namespace ins_ndt_fdie::ros_host
