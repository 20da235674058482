/**
 * @brief Base of the split deployment's nodelets, one per plugin kind (INS/GNSS filter, NDT
 * matcher, FDIE arbitrator, dynamic map), all in one nodelet manager: hosts the plugins of its
 * kind of the pipeline YAML (~pipeline, the offline runner's file; ~plugins: their names,
 * default every plugin of the kind) as a PipelinePart, subscribes to the inputs when a hosted
 * plugin observes the sensors, and exchanges the plugins' events with the other nodelets over
 * intra-process topics `split/<plugin>` (ins_ndt_fdie/PipelineEvent, published as shared
 * pointers: zero copy), delivered in the offline runner's order (pipeline_part.h).
 * Publishes the hosted plugins' events (EventPublisher) under the node handle's namespace
 * (launch the nodelets in one namespace: the topics are the generic host's), /diagnostics at
 * 1 Hz, and with a DynamicMap its maps (MapPublisher). Params as PipelineNodelet's, plus
 * ~plugins. Service ~finish (std_srvs/Trigger): ends the inputs (every nodelet then ends its
 * own); answers "pending: ..." (success false) until every cause is delivered, then the report.
 */
#pragma once

#include "event_publisher.h"
#include "hosted_plugins.h"
#include "input_subscribers.h"
#include "map_publisher.h"
#include "messages.h"

#include <ins_ndt_fdie/input_health.h>
#include <ins_ndt_fdie/pipeline_part.h>

#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace ins_ndt_fdie::ros_host {

class PartNodelet : public nodelet::Nodelet {
 protected:
  /** The classes this nodelet hosts. */
  virtual PluginKind kind() const = 0;

 private:
  void onInit() override;
  void start(const PipelineConfig& config, const std::vector<std::string>& hosted);
  void connectParts();
  void subscribeInputs(const PipelineConfig& config);
  void onInput(SensorMessage msg);
  void onPartMessage(const ins_ndt_fdie_msgs::PipelineEvent::ConstPtr& m);
  void publishPart(const PartMessage& m);
  void afterDelivery();
  bool onFinish(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response);
  std::string finishReport() const;
  void publishDiagnostics();
  void fail(const std::exception& e);

  ros_conversions::Frames frames_;
  std::unique_ptr<PipelinePart> part_;  ///< nullptr: no plugin of the kind, idle
  std::unique_ptr<EventPublisher> events_;
  std::unique_ptr<MapPublisher> maps_;
  std::unique_ptr<InputSubscribers> inputs_;
  InputHealth input_health_;
  std::map<std::string, ros::Publisher> part_publishers_;  ///< by hosted plugin
  std::vector<ros::Subscriber> part_subscribers_;
  ros::Publisher diagnostics_;
  ros::ServiceServer finish_;
  ros::WallTimer diagnostics_timer_;
  bool maps_final_ = false;
  uint32_t restarts_logged_ = 0;  ///< the part's generation last logged
  std::string failure_;           ///< a plugin's exception: this part stopped
};

}  // namespace ins_ndt_fdie::ros_host
