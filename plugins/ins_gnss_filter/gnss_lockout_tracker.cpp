/** @brief GnssLockoutTracker: lock-out start and end from the GNSS position decisions. */
#include "gnss_lockout_tracker.h"

#include <stdexcept>

namespace ins_ndt_fdie::ins {
namespace {

/** Index of a GNSS position kind, -1 for any other update. */
int gnssPositionIndex(UpdateKind kind) {
  switch (kind) {
    case UpdateKind::kGnssPosition:
      return 0;
    case UpdateKind::kGnssHorizontal:
      return 1;
    case UpdateKind::kGnssVertical:
      return 2;
    default:
      return -1;
  }
}

}  // namespace

GnssLockoutTracker::GnssLockoutTracker(int min_rejections) : min_rejections_(min_rejections) {
  if (min_rejections < 1)
    throw std::invalid_argument("GnssLockoutTracker: min_rejections must be >= 1, got " +
                                std::to_string(min_rejections));
}

std::vector<LockoutTransition> GnssLockoutTracker::add(
    const std::vector<UpdateDecision>& decisions) {
  std::vector<LockoutTransition> transitions;
  for (const UpdateDecision& d : decisions) {
    const int k = gnssPositionIndex(d.kind);
    if (k < 0) continue;
    const std::string kind = toString(d.kind);
    if (d.reason == DecisionReason::kRejectedChi2) {
      if (++rejections_[k] >= min_rejections_ && !locked_[k]) {
        locked_[k] = true;
        ++lockouts_;
        transitions.push_back({d.t, true, kind});
      }
    } else if (d.accepted) {
      rejections_[k] = 0;
      if (locked_[k]) transitions.push_back({d.t, false, kind});
      locked_[k] = false;
    }
  }
  return transitions;
}

bool GnssLockoutTracker::lockedOut() const {
  for (bool locked : locked_)
    if (locked) return true;
  return false;
}

}  // namespace ins_ndt_fdie::ins
