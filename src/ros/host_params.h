/**
 * @brief What both pipeline hosts (PipelineNodelet, the split deployment's PartNodelet) read
 * from their private parameters, and their checked input subscription.
 */
#pragma once

#include "event_publisher.h"
#include "input_subscribers.h"
#include "map_publisher.h"

#include <ins_ndt_fdie/input_health.h>
#include <ins_ndt_fdie/pipeline.h>

#include <ros/ros.h>

#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace ins_ndt_fdie::ros_host {

/** The pipeline YAML at ~pipeline (required) with ~topics/<role> overrides. */
PipelineConfig loadPipelineConfig(ros::NodeHandle& pnh);

/** ~map_frame, ~base_frame, ~publish_tf, ~odom_frame, ~output_dir; the config's primary. */
EventPublisherOptions eventPublisherOptions(ros::NodeHandle& pnh, const PipelineConfig& config);

/** ~map/publish_period_s, ~map/grid_min_height_m, ~map/grid_max_height_m. */
MapPublisherOptions mapPublisherOptions(ros::NodeHandle& pnh, const std::string& output_dir);

/** Whether one of the `hosted` plugins of `config` is of class `class_name`. */
bool hostsClass(const PipelineConfig& config, const std::vector<std::string>& hosted,
                const std::string& class_name);

/**
 * Subscribes to the config's input topics through `health` (~missing_input_timeout_s,
 * ~frames/<role> expected frame_ids with tf base_frame <- frame, ~queue_size): every arrival
 * is counted and checked there before it is decoded and handed to `sink`.
 */
std::unique_ptr<InputSubscribers> subscribeCheckedInputs(
    ros::NodeHandle& nh, ros::NodeHandle& pnh, const PipelineConfig& config,
    const std::string& base_frame, InputHealth& health, InputSubscribers::MessageSink sink,
    InputSubscribers::TransformSink static_transforms);

/** Lines "output TOPIC N" for every topic `events` and `maps` (may be null) published. */
void writeOutputCounts(std::ostream& out, const EventPublisher& events, const MapPublisher* maps);

/** The line "latency_s median M p95 P max X" of the primary solution's latencies, if any. */
void writeLatency(std::ostream& out, const EventPublisher& events);

}  // namespace ins_ndt_fdie::ros_host
