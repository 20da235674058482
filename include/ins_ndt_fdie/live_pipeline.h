/**
 * @brief A pipeline fed by pushed messages (live topics, `rosbag play`) that delivers exactly
 * what the offline runner delivers for the same data: the same input checks and reordering
 * by stamp within the pipeline's reorder window (TimeOrderingBuffer), the plugins built when
 * the first message is delivered (so the data's static transforms can arrive first), and a
 * restart of every plugin when the time jumps backwards (a bag played again).
 */
#pragma once

#include <ins_ndt_fdie/pipeline.h>
#include <ins_ndt_fdie/sensor_source.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

class LivePipeline {
 public:
  /** Called with each newly built pipeline (the host attaches its output observers). */
  using PipelineCreated = std::function<void(Pipeline&)>;

  /**
   * @param time_jump_reset_s a message older than the last delivered one by more than this
   *        [s] restarts the plugins (smaller steps back are counted skips, as offline).
   */
  LivePipeline(PipelineConfig config, std::string output_dir, double time_jump_reset_s = 1.0);
  ~LivePipeline();

  void onPipelineCreated(PipelineCreated callback) { on_created_ = std::move(callback); }
  /** Extrinsics for the plugins; used by the next pipeline built (not by one already running). */
  void addStaticTransforms(const std::vector<StaticTransform>& transforms);

  /**
   * Validates and buffers a message, then delivers every message the window releases.
   * Returns false when the message made the plugins restart (a time jump backwards).
   * Plugin exceptions propagate (the pipeline is then unusable: the host reports it).
   */
  bool push(SensorMessage msg);
  /** Delivers everything still buffered and the end of data; later pushes start anew. */
  void finish();

  /** The running pipeline; nullptr until the first message is delivered. */
  const Pipeline* pipeline() const { return pipeline_.get(); }
  const PipelineConfig& config() const { return config_; }
  /** Input counts and skips (by stream and reason) since the last restart. */
  const InputStats& stats() const { return stats_; }
  size_t restarts() const { return restarts_; }
  size_t delivered() const { return delivered_; }

 private:
  void deliver(const SensorMessage& msg);
  void restart();

  PipelineConfig config_;
  std::string output_dir_;
  double time_jump_reset_s_;
  std::vector<StaticTransform> static_transforms_;
  PipelineCreated on_created_;
  InputStats stats_;
  std::unique_ptr<TimeOrderingBuffer> buffer_;
  std::unique_ptr<Pipeline> pipeline_;
  Time last_delivered_ = -1e300;
  size_t restarts_ = 0, delivered_ = 0;
  bool finished_ = false;
};

}  // namespace ins_ndt_fdie
