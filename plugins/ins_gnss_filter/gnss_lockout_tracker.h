/** @brief GNSS lock-outs (runs of rejected GNSS position updates) from the filter's decisions. */
#pragma once

#include "error_state_ekf.h"

#include <string>
#include <vector>

namespace ins_ndt_fdie::ins {

/** A lock-out of one GNSS position kind started or ended at t. */
struct LockoutTransition {
  Time t = 0.0;
  bool started = true;
  std::string kind;  ///< toString(UpdateKind): gnss_position | gnss_horizontal | gnss_vertical
};

/**
 * A GNSS lock-out is a run of at least `min_rejections` consecutive GNSS position updates of
 * one kind (joint, horizontal or vertical rows of a fix) that the chi² gate rejected: the
 * filter's position then rests on the other sensors alone and the GNSS no longer checks it.
 * It starts at the min_rejections-th rejection and ends at the next fused update of that kind
 * (passed the gate, ungated or re-admitted by the lock-out guard). The tracker reads the
 * decision stream only; it does not change what the filter fuses.
 */
class GnssLockoutTracker {
 public:
  explicit GnssLockoutTracker(int min_rejections);

  /** Feeds decisions in time order; returns the lock-out transitions they cause. */
  std::vector<LockoutTransition> add(const std::vector<UpdateDecision>& decisions);

  /** True while any GNSS position kind is locked out. */
  bool lockedOut() const;
  long lockouts() const { return lockouts_; }

 private:
  static constexpr int kKinds = 3;  ///< joint, horizontal, vertical
  int min_rejections_;
  int rejections_[kKinds] = {0, 0, 0};
  bool locked_[kKinds] = {false, false, false};
  long lockouts_ = 0;
};

}  // namespace ins_ndt_fdie::ins
