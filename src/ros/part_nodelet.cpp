/** @brief PartNodelet: one plugin kind's nodelet of the split deployment (part_nodelet.h). */
#include "part_nodelet.h"

#include "host_params.h"
#include "part_message_conversions.h"

#include <diagnostic_msgs/DiagnosticArray.h>

#include <sstream>

namespace ins_ndt_fdie::ros_host {
namespace {

/** ~plugins as a YAML list or one string of names. */
std::vector<std::string> requestedPlugins(ros::NodeHandle& pnh) {
  std::vector<std::string> names;
  if (pnh.getParam("plugins", names)) return names;
  return splitNames(pnh.param<std::string>("plugins", ""));
}

}  // namespace

void PartNodelet::onInit() {
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  try {
    const PipelineConfig config = loadPipelineConfig(pnh);
    const std::vector<std::string> hosted = hostedPlugins(config, kind(), requestedPlugins(pnh));
    if (hosted.empty()) {
      NODELET_INFO("pipeline '%s' has no %s plugin: idle", config.name.c_str(),
                   kind().name.c_str());
    } else {
      start(config, hosted);
    }
  } catch (const std::exception& e) {
    NODELET_FATAL("%s nodelet: %s", kind().name.c_str(), e.what());
    throw;
  }
  finish_ = pnh.advertiseService("finish", &PartNodelet::onFinish, this);
}

void PartNodelet::start(const PipelineConfig& config, const std::vector<std::string>& hosted) {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  const EventPublisherOptions options = eventPublisherOptions(pnh, config);
  frames_ = options.frames;
  events_ = std::make_unique<EventPublisher>(nh, options);
  part_ = std::make_unique<PipelinePart>(
      config, hosted, options.output_dir, [this](const PartMessage& m) { publishPart(m); },
      pnh.param("time_jump_reset_s", 1.0));
  if (hostsClass(config, hosted, "ins_ndt_fdie::DynamicMap"))
    maps_ = std::make_unique<MapPublisher>(nh, mapPublisherOptions(pnh, options.output_dir),
                                           [this] { return part_->pipeline(); });
  part_->onPipelineCreated([this](Pipeline& p) {
    events_->attach(p);
    if (maps_) maps_->attach(p);
    input_health_.pipelineCreated();
  });
  connectParts();
  if (part_->observesSensors()) subscribeInputs(config);
  diagnostics_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  diagnostics_timer_ = nh.createWallTimer(
      ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { publishDiagnostics(); });
  std::string names;
  for (const std::string& name : hosted) names += " " + name;
  NODELET_INFO("%s nodelet: pipeline '%s' (%s), plugins:%s", kind().name.c_str(),
               config.name.c_str(), config.path.c_str(), names.c_str());
}

void PartNodelet::connectParts() {
  ros::NodeHandle& nh = getNodeHandle();
  // Unbounded queues: a dropped event or mark would stall the parts waiting for it.
  for (const std::string& plugin : part_->remoteObservedPlugins())
    part_publishers_[plugin] = nh.advertise<ins_ndt_fdie_msgs::PipelineEvent>("split/" + plugin, 0);
  for (const std::string& plugin : part_->observedRemotePlugins())
    part_subscribers_.push_back(
        nh.subscribe("split/" + plugin, 0, &PartNodelet::onPartMessage, this));
}

void PartNodelet::subscribeInputs(const PipelineConfig& config) {
  inputs_ = subscribeCheckedInputs(
      getNodeHandle(), getPrivateNodeHandle(), config, frames_.body, input_health_,
      [this](SensorMessage m) { onInput(std::move(m)); },
      [this](const std::vector<StaticTransform>& t) { part_->addStaticTransforms(t); });
}

void PartNodelet::onInput(SensorMessage msg) {
  if (!failure_.empty()) return;
  try {
    part_->push(std::move(msg));
    afterDelivery();
  } catch (const std::exception& e) {
    fail(e);
  }
  const std::string skip = input_health_.newSkip(part_->stats());
  if (!skip.empty())
    NODELET_WARN_THROTTLE(5.0, "input skipped: %s (see /diagnostics)", skip.c_str());
}

void PartNodelet::onPartMessage(const ins_ndt_fdie_msgs::PipelineEvent::ConstPtr& m) {
  if (!failure_.empty()) return;
  try {
    part_->receive(ros_conversions::fromRos(*m));
    afterDelivery();
  } catch (const std::exception& e) {
    fail(e);
  }
}

void PartNodelet::publishPart(const PartMessage& m) {
  const auto publisher = part_publishers_.find(m.plugin);
  if (publisher == part_publishers_.end()) return;  // no remote observer
  publisher->second.publish(
      boost::make_shared<ins_ndt_fdie_msgs::PipelineEvent>(ros_conversions::toRos(m, frames_)));
}

void PartNodelet::afterDelivery() {
  if (part_->generation() != restarts_logged_)
    NODELET_WARN("%s nodelet: the inputs jumped back in time: plugins restarted (%u so far)",
                 kind().name.c_str(), restarts_logged_ = part_->generation());
  if (maps_) maps_->update();
  if (maps_ && !maps_final_ && part_->finished()) {
    maps_->update(/*force=*/true);  // the map at the last scan, latched
    maps_final_ = true;
  }
}

void PartNodelet::fail(const std::exception& e) {
  failure_ = e.what();
  NODELET_ERROR("%s nodelet stopped: %s", kind().name.c_str(), e.what());
}

bool PartNodelet::onFinish(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
  response.success = false;
  if (!failure_.empty()) {
    response.message = "pipeline failed: " + failure_;
    return true;
  }
  if (part_) {
    try {
      part_->finish();
      afterDelivery();
    } catch (const std::exception& e) {
      fail(e);
      response.message = "pipeline failed: " + failure_;
      return true;
    }
    if (!part_->finished()) {
      response.message = "pending: " + part_->waitingFor();
      return true;
    }
  }
  response.success = true;
  response.message = finishReport();
  publishDiagnostics();
  return true;
}

std::string PartNodelet::finishReport() const {
  std::ostringstream s;
  if (!part_) return s.str();
  writeOutputCounts(s, *events_, maps_.get());
  if (part_->observesSensors())
    for (const auto& [key, value] : input_health_.report(part_->stats()).values)
      s << key << " " << value << "\n";
  s << "late_events " << part_->lateEvents() << "\nrestarts " << part_->generation() << "\n";
  writeLatency(s, *events_);
  return s.str();
}

void PartNodelet::publishDiagnostics() {
  if (!part_) return;
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  const std::string host = getName();
  if (part_->observesSensors())
    array.status.push_back(
        ros_conversions::toRos(input_health_.report(part_->stats()), host + ": inputs", host));
  HealthReport split;
  split.values["late_events"] = std::to_string(part_->lateEvents());
  split.values["restarts"] = std::to_string(part_->generation());
  split.values["stale_messages"] = std::to_string(part_->staleMessages());
  for (const ros::Subscriber& s : part_subscribers_)
    if (s.getNumPublishers() == 0) {
      split.level = HealthLevel::kError;
      split.reason = "no nodelet publishes " + s.getTopic() + " (is every plugin hosted?)";
    }
  if (split.level == HealthLevel::kOk && part_->lateEvents() > 0) {
    split.level = HealthLevel::kWarn;
    split.reason = "events delivered after a later input (not the offline order)";
  }
  if (!failure_.empty()) split = {HealthLevel::kError, "stopped: " + failure_, split.values};
  array.status.push_back(ros_conversions::toRos(split, host + ": split deployment", host));
  if (const Pipeline* p = part_->pipeline())
    for (const auto& plugin : p->plugins())
      array.status.push_back(
          ros_conversions::toRos(plugin->health(), host + ": " + plugin->name(), host));
  diagnostics_.publish(array);
}

}  // namespace ins_ndt_fdie::ros_host
