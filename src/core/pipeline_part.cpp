/** @brief PipelinePart: one host's plugins of a split pipeline, in the whole pipeline's order. */
#include <ins_ndt_fdie/pipeline_part.h>

#include <ins_ndt_fdie/config.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace ins_ndt_fdie {
namespace {

/** After every cause: what an upstream that has no plugin to wait for stands at. */
const CauseKey kTop{HUGE_VAL, "\x7f"};

}  // namespace

CauseKey endOfInputsCause() { return {HUGE_VAL, ""}; }

CauseKey endOfDataCause(size_t file_index) {
  char stream[32];
  std::snprintf(stream, sizeof(stream), "end_of_data/%04zu", file_index);
  return {HUGE_VAL, stream};
}

PipelinePart::PipelinePart(PipelineConfig config, std::vector<std::string> hosted,
                           std::string output_dir, Send send, double time_jump_s)
    : config_(std::move(config)),
      hosted_(std::move(hosted)),
      output_dir_(std::move(output_dir)),
      send_(std::move(send)),
      time_jump_s_(time_jump_s),
      buffer_(config_.topics.reorder_window_s, &stats_, config_.topics.max_stamp_jump_s) {
  const auto is_hosted = [this](const std::string& name) {
    return std::find(hosted_.begin(), hosted_.end(), name) != hosted_.end();
  };
  std::map<std::string, size_t> index_of;
  for (size_t i = 0; i < config_.plugins.size(); ++i) index_of[config_.plugins[i].name] = i;
  size_t first_hosted = config_.plugins.size();
  for (const std::string& name : hosted_) {
    if (index_of.count(name) == 0) {
      std::string names;
      for (const auto& spec : config_.plugins) names += (names.empty() ? "" : ", ") + spec.name;
      throw ConfigError(config_.path + ": no plugin is named '" + name +
                        "' (its plugins: " + names + ")");
    }
    first_hosted = std::min(first_hosted, index_of[name]);
  }
  for (const PluginSpec& spec : config_.plugins) {
    for (const std::string& observed : spec.observes) {
      if (is_hosted(spec.name) && observed == kSensorsNode) observes_sensors_ = true;
      if (observed == kSensorsNode || is_hosted(spec.name) == is_hosted(observed)) continue;
      if (!is_hosted(spec.name)) {
        remote_observed_hosted_.insert(observed);
      } else {
        (index_of.at(observed) < first_hosted ? forward_ : feedback_).insert(observed);
      }
    }
  }
}

PipelinePart::~PipelinePart() = default;

std::vector<std::string> PipelinePart::observedRemotePlugins() const {
  std::vector<std::string> out(forward_.begin(), forward_.end());
  out.insert(out.end(), feedback_.begin(), feedback_.end());
  return out;
}

void PipelinePart::addStaticTransforms(const std::vector<StaticTransform>& transforms) {
  static_transforms_.insert(static_transforms_.end(), transforms.begin(), transforms.end());
}

void PipelinePart::push(SensorMessage msg) {
  const Time t = stampOf(msg.payload);
  if (awaiting_jump_from_) {
    if (!std::isfinite(t) || t >= *awaiting_jump_from_ - time_jump_s_)
      return stats_.countSkip(msg.stream, "before_restart");
    awaiting_jump_from_.reset();
  } else if (std::isfinite(t) && t < last_own_.stamp - time_jump_s_ && !finishing_) {
    restart(generation_ + 1, /*told_by_another_part=*/false);  // this input is the jump
  }
  if (finishing_) return stats_.countSkip(msg.stream, "after_finish");
  buffer_.push(std::move(msg));
  while (auto ready = buffer_.popReady()) releaseInput(std::move(*ready));
  step();
}

void PipelinePart::restart(uint32_t generation, bool told_by_another_part) {
  const Time last_input = last_own_.stamp;
  generation_ = generation;
  pipeline_.reset();
  stats_ = InputStats();
  buffer_ =
      TimeOrderingBuffer(config_.topics.reorder_window_s, &stats_, config_.topics.max_stamp_jump_s);
  own_.clear();
  last_own_ = {};
  remote_.clear();
  mark_of_.clear();
  done_ = running_ = last_run_ = {};
  pending_datum_.reset();
  last_stamp_ = 0.0;
  for (const std::string& plugin : remote_observed_hosted_)
    sendMessage({plugin, done_, {}, nullptr, false, std::nullopt});
  awaiting_jump_from_.reset();
  if (told_by_another_part && observes_sensors_ && last_input > CauseKey{}.stamp)
    awaiting_jump_from_ = last_input;
}

void PipelinePart::releaseInput(SensorMessage msg) {
  last_own_ = {stampOf(msg.payload), msg.stream};
  own_.push_back({last_own_, std::move(msg), ""});
}

void PipelinePart::receive(const PartMessage& m) {
  // After the finish, nothing restarts: a newer generation's messages are dropped too.
  if (m.generation < generation_ || (m.generation > generation_ && finishing_)) {
    ++stale_messages_;
    return;
  }
  if (m.generation > generation_) restart(m.generation, /*told_by_another_part=*/true);
  if (m.datum) {
    if (pipeline_) {
      Datum shared = pipeline_->context().datum;  // a handle: sets the plugins' datum
      shared.setIfUnset(*m.datum);
    } else if (!pending_datum_) {
      pending_datum_ = m.datum;
    }
  }
  if (m.event) {
    remote_[m.cause].push_back(m);
  } else {
    CauseKey& mark = mark_of_[m.plugin];
    if (mark < m.cause) mark = m.cause;
  }
  if (m.finishing && !finishing_) return finish();
  step();
}

void PipelinePart::finish() {
  if (finishing_) return;
  finishing_ = true;
  while (auto rest = buffer_.popAny()) releaseInput(std::move(*rest));
  own_.push_back({endOfInputsCause(), std::nullopt, ""});
  for (size_t i = 0; i < config_.plugins.size(); ++i) {
    const std::string& name = config_.plugins[i].name;
    const bool hosted = std::find(hosted_.begin(), hosted_.end(), name) != hosted_.end();
    own_.push_back({endOfDataCause(i), std::nullopt, hosted ? name : ""});
  }
  for (const std::string& plugin : remote_observed_hosted_)  // the others finish too
    sendMessage({plugin, done_, {}, nullptr, true, std::nullopt});
  step();
}

bool PipelinePart::finished() const {
  const CauseKey last = endOfDataCause(config_.plugins.size() - 1);
  return finishing_ && own_.empty() && remote_.empty() && last <= done_ &&
         last <= lowestMark(forward_) && last <= lowestMark(feedback_);
}

std::string PipelinePart::waitingFor() const {
  for (const auto* plugins : {&forward_, &feedback_})
    for (const std::string& p : *plugins) {
      const auto mark = mark_of_.find(p);
      if (mark == mark_of_.end() || mark->second < done_) return "waiting for " + p + "'s part";
    }
  return "";
}

void PipelinePart::step() {
  while (runNextCause()) {
  }
}

bool PipelinePart::runNextCause() {
  deliverLate();
  const CauseKey next_own = own_.empty() ? kTop : own_.front().key;
  const CauseKey next_remote = remote_.empty() ? kTop : remote_.begin()->first;
  const CauseKey next = std::min(next_own, next_remote);
  const CauseKey bound = std::min(lowestMark(forward_), ownBound());
  if (next < kTop && next <= bound && done_ <= lowestMark(feedback_)) {
    runCause(next);
    return true;
  }
  // Nothing of the causes up to `bound` is here nor will come: the mark moves on.
  if (bound < kTop && done_ < bound && bound < next) advanceTo(bound);
  return false;
}

CauseKey PipelinePart::lowestMark(const std::set<std::string>& plugins) const {
  CauseKey lowest = kTop;
  for (const std::string& p : plugins) {
    const auto mark = mark_of_.find(p);
    lowest = std::min(lowest, mark == mark_of_.end() ? CauseKey{} : mark->second);
  }
  return lowest;
}

CauseKey PipelinePart::ownBound() const {
  // Inputs are released in key order: none before the newest released one is still to come.
  return observes_sensors_ && !finishing_ ? last_own_ : kTop;
}

void PipelinePart::runCause(const CauseKey& cause) {
  ensurePipeline();
  running_ = cause;
  if (!own_.empty() && own_.front().key == cause) {
    const OwnCause own = std::move(own_.front());
    own_.pop_front();
    if (own.input) {
      last_stamp_ = stampOf(own.input->payload);
      pipeline_->enqueueInput(*own.input);
    } else if (!own.end_of_data_of.empty()) {
      pipeline_->enqueueEndOfData(own.end_of_data_of, last_stamp_);
    }
  }
  deliverRemote(cause);
  last_run_ = cause;
  advanceTo(cause);
}

void PipelinePart::deliverRemote(const CauseKey& cause) {
  const auto events = remote_.find(cause);
  if (events != remote_.end()) {
    for (const PartMessage& m : events->second) pipeline_->enqueueRemote(m.plugin, m.path, m.event);
    remote_.erase(events);
  }
  pipeline_->deliverQueued();
}

void PipelinePart::deliverLate() {
  while (!remote_.empty() && remote_.begin()->first <= done_) {
    const CauseKey cause = remote_.begin()->first;
    for (const PartMessage& m : remote_.begin()->second)
      if (cause < last_run_ || (cause == last_run_ && forward_.count(m.plugin) > 0)) ++late_events_;
    ensurePipeline();
    running_ = cause;
    deliverRemote(cause);
    last_run_ = std::max(last_run_, cause);
  }
}

void PipelinePart::advanceTo(const CauseKey& done) {
  if (!(done_ < done)) return;
  done_ = done;
  for (const std::string& plugin : remote_observed_hosted_)
    sendMessage({plugin, done_, {}, nullptr, finishing_, std::nullopt});
}

void PipelinePart::ensurePipeline() {
  if (pipeline_) return;
  pipeline_ = std::make_unique<Pipeline>(config_, output_dir_, static_transforms_, hosted_);
  pipeline_->onRemoteBound([this](const std::string& sender, const CascadePath& path,
                                  const TimedEvent& e) { send(sender, path, e.clone()); });
  if (pending_datum_) {
    Datum shared = pipeline_->context().datum;
    shared.setIfUnset(*pending_datum_);
  }
  if (on_created_) on_created_(*pipeline_);
}

void PipelinePart::send(const std::string& plugin, const CascadePath& path,
                        std::shared_ptr<const TimedEvent> event) {
  std::optional<Geodetic> datum;
  if (pipeline_ && pipeline_->context().datum.isSet()) datum = pipeline_->context().datum.origin();
  sendMessage({plugin, running_, path, std::move(event), finishing_, datum});
}

void PipelinePart::sendMessage(PartMessage m) {
  m.generation = generation_;
  send_(m);
}

}  // namespace ins_ndt_fdie
