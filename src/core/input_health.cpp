/** @brief InputHealth: live input counts, skips and silent topics as a HealthReport. */
#include <ins_ndt_fdie/input_health.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ins_ndt_fdie {

void InputHealth::configure(const TopicMap& topics, double missing_after_s) {
  topics_ = topics;
  missing_after_s_ = missing_after_s;
}

void InputHealth::received(const std::string& stream, Time t) {
  ++received_[stream];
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
  for (const auto& [stream, count] : received_) h.values["received " + stream] = std::to_string(count);
  for (const InputStats* stats : {static_cast<const InputStats*>(&decode_stats_), &ordering})
    for (const auto& [key, count] : stats->skippedByReason())
      h.values["skipped " + key] = std::to_string(count);
  if (decode_stats_.totalSkipped() + ordering.totalSkipped() > 0) {
    h.level = HealthLevel::kWarn;
    h.reason = "input messages skipped (see the skipped values)";
  }
  const bool waited = std::isfinite(first_) && newest_ - first_ >= missing_after_s_;
  if (!waited) return h;
  std::ostringstream silent;
  for (const auto& [role, topic] : topics_.topic_by_role) {
    if (received_.count(topic)) continue;
    const auto& req = topics_.required_roles;
    const bool required = std::find(req.begin(), req.end(), role) != req.end();
    silent << (silent.tellp() > 0 ? "; " : "") << "no messages on " << topic << " (" << role
           << (required ? ", required" : "") << ")";
    h.level = std::max(h.level, required ? HealthLevel::kError : HealthLevel::kWarn);
  }
  if (silent.tellp() > 0) h.reason = silent.str();
  return h;
}

}  // namespace ins_ndt_fdie
