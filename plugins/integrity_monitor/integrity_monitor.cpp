/** @brief IntegrityMonitor plugin: epoch matching, events, CSV (the levels: integrity_evaluator).
 */
#include "integrity_monitor.h"

#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/gnss_lockout_event.h>

#include <cmath>
#include <filesystem>

namespace ins_ndt_fdie {

IMPLEMENTS_MRPT_OBJECT(IntegrityMonitor, PluginBase, ins_ndt_fdie)

namespace {
constexpr double kSubFilterWait_s = 1.0;     // a sub-filter this far behind has stopped
constexpr double kSubFilterHistory_s = 2.0;  // its epochs kept for matching
}  // namespace

void IntegrityMonitor::initialize(const mrpt::containers::yaml& params,
                                  const PipelineContext& context) {
  params_ = loadParams<integrity::IntegrityMonitorParams>(params, name() + ".params");
  evaluator_.emplace(params_);
  sub_history_.assign(evaluator_->specs().size(), {});
  if (params_.write_csv && !context.output_dir.empty()) {
    std::filesystem::create_directories(context.output_dir);
    const std::string file = params_.csv_file_name.empty()
                                 ? "integrity_" + params_.solution_name + ".csv"
                                 : params_.csv_file_name;
    csv_ = std::make_unique<integrity::IntegrityCsv>(
        (std::filesystem::path(context.output_dir) / file).string());
  }
}

void IntegrityMonitor::onNavSolution(const NavSolutionEvent& e) {
  const NavSolution& s = e.solution;
  if (s.solution == params_.solution_name) {
    pending_.push_back(s.state);
  } else {
    for (size_t j = 0; j < sub_history_.size(); ++j) {
      if (s.solution != evaluator_->specs()[j].solution) continue;
      std::deque<NavState>& history = sub_history_[j];
      if (!history.empty() && !(s.state.t > history.back().t)) return;  // RTS or replays
      history.push_back(s.state);
      while (history.front().t < s.state.t - kSubFilterHistory_s) history.pop_front();
    }
  }
  evaluateReady(false);
}

void IntegrityMonitor::onFdieDecision(const FdieDecisionEvent& e) {
  if (e.decision.fed_back) return;
  ++exclusions_;
  if (!pending_events_.empty()) pending_events_ += ";";
  pending_events_ += "fde_excluded_ndt:" + e.decision.reason;
}

void IntegrityMonitor::OnEvent(const mrpt::system::mrptEvent& e) {
  const auto* lock = e.getAs<GnssLockoutEvent>();
  if (!lock) return PluginBase::OnEvent(e);
  lockouts_ += lock->started;
  lockout_transitions_.push_back(
      {lock->stamp_s, lock->source, lock->source + ":" + lock->text(), lock->started, lock->kind});
}

bool IntegrityMonitor::applyLockouts(Time t, std::string& events) {
  while (!lockout_transitions_.empty() && lockout_transitions_.front().t <= t) {
    const LockoutTransition& lock = lockout_transitions_.front();
    events += (events.empty() ? "" : ";") + lock.text;
    if (lock.source == params_.gnss_lockout_source) {
      if (lock.started) {
        locked_kinds_.insert(lock.kind);
      } else {
        locked_kinds_.erase(lock.kind);
      }
    }
    lockout_transitions_.pop_front();
  }
  return !locked_kinds_.empty();
}

void IntegrityMonitor::onEndOfData(const EndOfDataEvent&) {
  evaluateReady(true);
  if (csv_) csv_->flush();
}

void IntegrityMonitor::evaluateReady(bool flush) {
  while (!pending_.empty()) {
    const Time t = pending_.front().t;
    bool ready = flush || pending_.back().t - t > kSubFilterWait_s;
    if (!ready) {
      ready = true;
      for (const auto& history : sub_history_)
        ready = ready && !history.empty() && history.back().t >= t;
    }
    if (!ready) return;
    evaluate(pending_.front());
    pending_.pop_front();
  }
}

std::optional<NavState> IntegrityMonitor::nearestSubState(size_t j, Time t) const {
  const NavState* best = nullptr;
  for (const NavState& s : sub_history_[j])
    if (!best || std::abs(s.t - t) < std::abs(best->t - t)) best = &s;
  if (!best || std::abs(best->t - t) > params_.max_time_offset_s) return std::nullopt;
  return *best;
}

void IntegrityMonitor::evaluate(const NavState& primary) {
  std::vector<std::optional<NavState>> subs;
  for (size_t j = 0; j < sub_history_.size(); ++j) subs.push_back(nearestSubState(j, primary.t));
  std::string events = pending_events_;
  pending_events_.clear();
  const bool locked_out = applyLockouts(primary.t, events);
  IntegrityStatus status = evaluator_->evaluate(primary, subs, locked_out);
  status.events = events;
  ++epochs_;
  locked_out_epochs_ += locked_out;
  unavailable_ += !status.available;
  alerts_ += status.alert();
  detections_ += status.fault_detected;
  const auto& inflation = evaluator_->inflation();
  if (csv_)
    csv_->write(status, {inflation[integrity::kLateral], inflation[integrity::kLongitudinal],
                         inflation[integrity::kVertical]});
  publishEvent(IntegrityEvent(status));
}

HealthReport IntegrityMonitor::health() const {
  HealthReport h;
  h.values["epochs"] = std::to_string(epochs_);
  h.values["unavailable"] = std::to_string(unavailable_);
  h.values["alerts"] = std::to_string(alerts_);
  h.values["faults_detected"] = std::to_string(detections_);
  h.values["fde_exclusions"] = std::to_string(exclusions_);
  h.values["gnss_lockouts"] = std::to_string(lockouts_);
  h.values["gnss_locked_out_epochs"] = std::to_string(locked_out_epochs_);
  if (evaluator_)
    for (const auto& [reason, count] : evaluator_->skips())
      h.values["unavailable." + reason] = std::to_string(count);
  if (epochs_ == 0) {
    h.level = HealthLevel::kWarn;
    h.reason = "no epoch of " + params_.solution_name + " yet";
  } else if (alerts_ > 0) {
    h.level = HealthLevel::kWarn;
    h.reason = "integrity alerts raised";
  }
  return h;
}

mrpt::containers::yaml IntegrityMonitor::defaultParams() const {
  return paramsToYaml(integrity::IntegrityMonitorParams{});
}

}  // namespace ins_ndt_fdie
