/** @brief InputHealth: live input counts, skips and silent topics as a HealthReport. */
#include <ins_ndt_fdie/input_health.h>

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie {

void InputHealth::configure(const TopicMap& topics, double missing_after_s) {
  topics_ = topics;
  missing_after_s_ = missing_after_s;
}

void InputHealth::expectFrame(const std::string& stream, const std::string& frame,
                              const std::string& base_frame) {
  expected_frames_[stream] = {frame, base_frame, 0};
}

bool InputHealth::acceptFrame(const std::string& stream, const std::string& frame_id) {
  const auto it = expected_frames_.find(stream);
  if (it == expected_frames_.end() || it->second.frame == frame_id) return true;
  decode_stats_.countSkip(
      stream, "wrong_frame_id '" + frame_id + "' (expected '" + it->second.frame + "')");
  return false;
}

void InputHealth::transformsReceived(const std::vector<StaticTransform>& transforms) {
  transforms_.insert(transforms_.end(), transforms.begin(), transforms.end());
}

bool InputHealth::transformKnown(const ExpectedFrame& e) const {
  return e.frame == e.base_frame || lookupStaticTransform(transforms_, e.base_frame, e.frame);
}

void InputHealth::pipelineCreated() {
  for (auto& [stream, e] : expected_frames_) {
    e.pipeline_without_transform = !transformKnown(e);
    // The messages received so far are buffered for these plugins.
    if (e.pipeline_without_transform) e.without_transform += received_[stream];
  }
}

std::string InputHealth::missingTransform(const std::string& stream) const {
  const auto it = expected_frames_.find(stream);
  if (it == expected_frames_.end() || !it->second.pipeline_without_transform) return "";
  return "no tf " + it->second.base_frame + " <- " + it->second.frame + " for " + stream;
}

void InputHealth::received(const std::string& stream, Time t) {
  ++received_[stream];
  if (!missingTransform(stream).empty()) ++expected_frames_[stream].without_transform;
  if (!std::isfinite(t)) return;
  if (!std::isfinite(first_)) first_ = t;
  newest_ = std::isfinite(newest_) ? std::max(newest_, t) : t;
}

std::string InputHealth::newSkip(const InputStats& ordering) {
  std::string latest;
  for (const InputStats* stats : {static_cast<const InputStats*>(&decode_stats_), &ordering}) {
    for (const auto& [key, count] : stats->skippedByReason()) {
      size_t& seen = seen_skips_[key];
      if (count != seen) latest = key;
      seen = count;
    }
  }
  return latest;
}

HealthReport InputHealth::report(const InputStats& ordering) const {
  HealthReport h;
  std::vector<std::string> reasons;
  for (const auto& [stream, count] : received_)
    h.values["received " + stream] = std::to_string(count);
  for (const InputStats* stats : {static_cast<const InputStats*>(&decode_stats_), &ordering})
    for (const auto& [key, count] : stats->skippedByReason())
      h.values["skipped " + key] = std::to_string(count);
  if (decode_stats_.totalSkipped() + ordering.totalSkipped() > 0) {
    h.level = HealthLevel::kWarn;
    reasons.push_back("input messages skipped (see the skipped values)");
  }
  for (const auto& [stream, e] : expected_frames_) {
    if (e.without_transform == 0) continue;
    h.values["without tf " + stream] = std::to_string(e.without_transform);
    h.level = std::max(h.level, HealthLevel::kWarn);
    reasons.push_back("no tf " + e.base_frame + " <- " + e.frame + " for " + stream + " (" +
                      std::to_string(e.without_transform) +
                      " messages): the plugins use their params' mounting");
  }
  const bool waited = std::isfinite(first_) && newest_ - first_ >= missing_after_s_;
  for (const auto& [role, topic] : topics_.topic_by_role) {
    if (!waited || received_.count(topic)) continue;
    const auto& req = topics_.required_roles;
    const bool required = std::find(req.begin(), req.end(), role) != req.end();
    reasons.push_back("no messages on " + topic + " (" + role + (required ? ", required" : "") +
                      ")");
    h.level = std::max(h.level, required ? HealthLevel::kError : HealthLevel::kWarn);
  }
  // The most severe first: silent topics, then missing extrinsics, then skips.
  for (auto r = reasons.rbegin(); r != reasons.rend(); ++r)
    h.reason += (h.reason.empty() ? "" : "; ") + *r;
  return h;
}

}  // namespace ins_ndt_fdie
