/** @brief LivePipeline: pushed messages through the offline input checks and the plugins. */
#include <ins_ndt_fdie/live_pipeline.h>

#include <cmath>

namespace ins_ndt_fdie {

LivePipeline::LivePipeline(PipelineConfig config, std::string output_dir, double time_jump_reset_s)
    : config_(std::move(config)),
      output_dir_(std::move(output_dir)),
      time_jump_reset_s_(time_jump_reset_s),
      buffer_(std::make_unique<TimeOrderingBuffer>(config_.topics.reorder_window_s, &stats_,
                                                   config_.topics.max_stamp_jump_s)) {}

LivePipeline::~LivePipeline() = default;

void LivePipeline::addStaticTransforms(const std::vector<StaticTransform>& transforms) {
  static_transforms_.insert(static_transforms_.end(), transforms.begin(), transforms.end());
}

void LivePipeline::restart() {
  ++restarts_;
  pipeline_.reset();
  stats_ = InputStats();
  buffer_ = std::make_unique<TimeOrderingBuffer>(config_.topics.reorder_window_s, &stats_,
                                                 config_.topics.max_stamp_jump_s);
  last_delivered_ = -1e300;
  finished_ = false;
}

bool LivePipeline::push(SensorMessage msg) {
  const Time t = stampOf(msg.payload);
  const bool time_jump = std::isfinite(t) && t < last_delivered_ - time_jump_reset_s_;
  if (finished_ || time_jump) restart();
  buffer_->push(std::move(msg));
  while (auto ready = buffer_->popReady()) deliver(*ready);
  return !time_jump;
}

void LivePipeline::deliver(const SensorMessage& msg) {
  if (!pipeline_) {
    pipeline_ = std::make_unique<Pipeline>(config_, output_dir_, static_transforms_);
    if (on_created_) on_created_(*pipeline_);
  }
  last_delivered_ = stampOf(msg.payload);
  ++delivered_;
  pipeline_->feed(msg);
}

void LivePipeline::finish() {
  while (auto rest = buffer_->popAny()) deliver(*rest);
  if (pipeline_) pipeline_->endOfData(last_delivered_);
  finished_ = true;
}

}  // namespace ins_ndt_fdie
