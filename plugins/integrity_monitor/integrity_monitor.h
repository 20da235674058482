/** @brief IntegrityMonitor plugin: protection levels and alerts per epoch of the primary. */
#pragma once

#include "integrity_csv.h"
#include "integrity_evaluator.h"

#include <ins_ndt_fdie/plugin_base.h>

#include <deque>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/**
 * Observes the primary solution, the sub-filters' solutions (each without one measurement
 * class) and the FDE's decisions. Per primary epoch, once every sub-filter has published up to
 * its time (or a second later, when one stopped), the sub-filter epochs nearest in time
 * (within max_time_offset_s) go to the IntegrityEvaluator; the result is published as an
 * IntegrityEvent and written to DIR/integrity_<solution>.csv. The FDE's exclusions since the
 * previous epoch ride along in IntegrityStatus::events, and so do the GNSS lock-outs
 * (GnssLockoutEvent, picked out in OnEvent) of the observed filters, at the first epoch at or
 * after their time; while gnss_lockout_source is locked out, the epochs are alerted.
 */
class IntegrityMonitor : public PluginBase {
  DEFINE_MRPT_OBJECT(IntegrityMonitor, ins_ndt_fdie)

 public:
  void initialize(const mrpt::containers::yaml& params, const PipelineContext& context) override;
  HealthReport health() const override;
  mrpt::containers::yaml defaultParams() const override;

 protected:
  void onNavSolution(const NavSolutionEvent& e) override;
  void onFdieDecision(const FdieDecisionEvent& e) override;
  void onEndOfData(const EndOfDataEvent& e) override;
  /** GnssLockoutEvents here (PluginBase does not dispatch them), every other event as usual. */
  void OnEvent(const mrpt::system::mrptEvent& e) override;

 private:
  /** Evaluates the pending primary epochs whose sub-filter epochs are known (all: flush). */
  void evaluateReady(bool flush);
  void evaluate(const NavState& primary);
  std::optional<NavState> nearestSubState(size_t j, Time t) const;
  /** Applies the lock-out transitions up to t (events text, locked kinds); true: locked out. */
  bool applyLockouts(Time t, std::string& events);

  struct LockoutTransition {
    Time t;
    std::string source, text;
    bool started;
    std::string kind;
  };

  integrity::IntegrityMonitorParams params_;
  std::optional<integrity::IntegrityEvaluator> evaluator_;
  std::unique_ptr<integrity::IntegrityCsv> csv_;
  std::deque<NavState> pending_;
  std::vector<std::deque<NavState>> sub_history_;
  std::string pending_events_;
  std::deque<LockoutTransition> lockout_transitions_;  ///< not yet applied, in arrival order
  std::set<std::string> locked_kinds_;                 ///< of gnss_lockout_source, locked out now
  size_t epochs_ = 0, unavailable_ = 0, alerts_ = 0, detections_ = 0, exclusions_ = 0;
  size_t lockouts_ = 0, locked_out_epochs_ = 0;
};

}  // namespace ins_ndt_fdie
