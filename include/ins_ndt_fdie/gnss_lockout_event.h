/** @brief GnssLockoutEvent: a filter's GNSS lock-out started or ended (for integrity alerts). */
#pragma once

#include <ins_ndt_fdie/events.h>

#include <string>

namespace ins_ndt_fdie {

/**
 * Published by the INS/GNSS filter when a GNSS lock-out starts or ends (a run of GNSS position
 * fixes of one kind rejected by the chi² gate: gnss_lockout_tracker.h). Not one of the events
 * PluginBase dispatches: an observer that needs it (the integrity monitor) picks it out in its
 * own OnEvent. The split deployment carries it between nodelets (PipelineEvent
 * KIND_GNSS_LOCKOUT).
 */
struct GnssLockoutEvent : public EventOf<GnssLockoutEvent> {
  GnssLockoutEvent(const std::string& source_name, Time t, bool lockout_started,
                   const std::string& update_kind)
      : EventOf(t), source(source_name), started(lockout_started), kind(update_kind) {}
  std::string source;   ///< the filter plugin's name
  bool started = true;  ///< false: ended (a fix of that kind fused again)
  std::string kind;     ///< gnss_position | gnss_horizontal | gnss_vertical
  /** "gnss_lockout_start:KIND" or "gnss_lockout_end:KIND". */
  std::string text() const {
    return std::string(started ? "gnss_lockout_start:" : "gnss_lockout_end:") + kind;
  }
};

}  // namespace ins_ndt_fdie
