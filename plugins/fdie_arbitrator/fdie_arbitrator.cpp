/** @brief FdieArbitrator plugin: per scan, the FDE's choice of INS/GNSS or NDT (paper §2.4.2). */
#include "fdie_arbitrator.h"

#include <ins_ndt_fdie/log_throttle.h>
#include <ins_ndt_fdie/config.h>

#include <cmath>
#include <filesystem>

namespace ins_ndt_fdie {

IMPLEMENTS_MRPT_OBJECT(FdieArbitrator, PluginBase, ins_ndt_fdie)

std::optional<NavState> navStateAt(const std::deque<NavState>& states, Time t,
                                   double max_offset_s) {
  if (states.empty() || !std::isfinite(t)) return std::nullopt;
  if (t <= states.front().t || t >= states.back().t) {
    const NavState& nearest = t <= states.front().t ? states.front() : states.back();
    if (std::abs(t - nearest.t) <= max_offset_s) return nearest;
    return std::nullopt;
  }
  size_t i = 1;
  while (states[i].t < t) ++i;  // states[i - 1].t < t <= states[i].t
  const NavState& a = states[i - 1];
  const NavState& b = states[i];
  const double f = (t - a.t) / (b.t - a.t);
  NavState s = f < 0.5 ? a : b;  // covariance (and anything else) of the nearer state
  s.t = t;
  s.position_enu_m = a.position_enu_m + f * (b.position_enu_m - a.position_enu_m);
  s.velocity_enu_mps = a.velocity_enu_mps + f * (b.velocity_enu_mps - a.velocity_enu_mps);
  s.attitude = a.attitude.slerp(f, b.attitude);
  return s;
}

void FdieArbitrator::initialize(const mrpt::containers::yaml& params,
                                const PipelineContext& context) {
  params_ = loadParams<FdieArbitratorParams>(params, name() + ".params");
  fde_.emplace(params_.fde);
  if (params_.write_decisions_csv && !context.output_dir.empty()) {
    std::filesystem::create_directories(context.output_dir);
    log_ = fdie::DecisionLog((std::filesystem::path(context.output_dir) /
                              ("fdie_decisions_" + params_.solution_name + ".csv"))
                                 .string());
  }
}

namespace {
double horizontalStd(const Eigen::Matrix3d& c) {
  return std::sqrt(std::max(c.topLeftCorner<2, 2>().trace(), 0.0));
}
}  // namespace

void FdieArbitrator::onNavState(const NavStateEvent& e) {
  if (!params_.nav_state_source.empty() && e.source != params_.nav_state_source) return;
  if (!states_.empty() && !(e.state.t > states_.back().t)) {
    if (isPowerOfTen(++out_of_order_states_))
      logFmt(mrpt::system::LVL_WARN, "NavState at %.3f not after %.3f: ignored (%zu so far)",
             e.state.t, states_.back().t, out_of_order_states_);
    return;
  }
  states_.push_back(e.state);
  while (states_.front().t < e.state.t - params_.state_buffer_s) states_.pop_front();
}

void FdieArbitrator::skipScan(const ScanMatch& match, const std::string& reason,
                              const std::string& detail) {
  const size_t count = ++reasons_[reason];
  if (isPowerOfTen(count))
    logFmt(mrpt::system::LVL_WARN, "scan at %.3f: no FDE decision, %s (%zu so far)", match.t,
           detail.c_str(), count);
  FdieDecision d;
  d.t = match.t;
  d.solution = params_.solution_name;
  d.choice = "none";
  d.reason = reason;
  d.detail = detail;
  d.fdi_height_branch = match.fdi_height_branch;
  d.fdi_roll_branch = match.fdi_roll_branch;
  publishDecision(d, {});
}

void FdieArbitrator::publishDecision(const FdieDecision& d, const fdie::DecisionContext& c) {
  log_.write(d, c);
  publishEvent(FdieDecisionEvent(d));
}

void FdieArbitrator::onScanMatch(const ScanMatchEvent& e) {
  if (!params_.scan_match_source.empty() && e.source != params_.scan_match_source) return;
  if (!fde_) return;  // not initialized
  ++scans_;
  const std::optional<NavState> ins = navStateAt(states_, e.match.t, params_.fde.max_time_offset_s);
  if (!ins) {
    ++no_state_;
    skipScan(
        e.match, "no_nav_state",
        fdie::format("no INS/GNSS state within %.3g s of the scan", params_.fde.max_time_offset_s));
    return;
  }
  last_ = fde_->evaluate(*ins, e.match);
  const fdie::OdometryFdeResult& r = *last_;
  ++reasons_[r.reason];
  if (r.integrity.alert()) ++integrity_alerts_;
  FdieDecision d;
  d.t = e.match.t;
  d.solution = params_.solution_name;
  d.choice = fdie::toString(r.choice);
  d.reason = r.reason;
  d.detail = r.detail;
  d.ndt_health = r.ndt_health;
  d.test_performed = r.test_performed;
  d.test_statistic = r.test_statistic;
  d.test_threshold = r.test_threshold;
  d.test_dof = r.test_dof;
  d.fdi_height_branch = e.match.fdi_height_branch;
  d.fdi_roll_branch = e.match.fdi_roll_branch;
  d.fed_back = r.ndt_accepted;
  fdie::DecisionContext c;
  if (r.ndt_health == "ok")
    c.ndt_horizontal_std_m = horizontalStd(e.match.covariance.topLeftCorner<3, 3>());
  c.ins_horizontal_std_m = horizontalStd(ins->covariance.topLeftCorner<3, 3>());
  if (r.test_performed) c.position_difference_m = r.difference.head<3>().norm();
  c.hpl_m = r.integrity.horizontal_protection_level_m;
  c.vpl_m = r.integrity.vertical_protection_level_m;
  publishDecision(d, c);
  publishEvent(IntegrityEvent(r.integrity));
  // The registration the FDE did not exclude, for the plugins that fuse it (the aided filter).
  if (r.ndt_accepted) publishEvent(ScanMatchEvent(name(), e.match));
  if (r.choice == fdie::FdeChoice::kNone) {
    ++chose_none_;
    return;
  }
  (r.choice == fdie::FdeChoice::kInsGnssLidar ? chose_ndt_ : chose_ins_)++;
  NavSolution out;
  out.solution = params_.solution_name;
  out.state = r.solution;
  out.state.t = e.match.t;
  out.has_velocity = true;
  out.has_attitude = true;
  publishEvent(NavSolutionEvent(out));
}

void FdieArbitrator::onEndOfData(const EndOfDataEvent&) { log_.flush(); }

HealthReport FdieArbitrator::health() const {
  HealthReport h;
  h.values["scans"] = std::to_string(scans_);
  h.values["chose_ins_gnss_lidar"] = std::to_string(chose_ndt_);
  h.values["chose_ins_gnss"] = std::to_string(chose_ins_);
  h.values["chose_none"] = std::to_string(chose_none_);
  h.values["scans_without_nav_state"] = std::to_string(no_state_);
  h.values["integrity_alerts"] = std::to_string(integrity_alerts_);
  h.values["nav_states_out_of_order"] = std::to_string(out_of_order_states_);
  for (const auto& [reason, count] : reasons_) h.values["reason." + reason] = std::to_string(count);
  if (last_) {
    h.values["last_test_statistic"] = std::to_string(last_->test_statistic);
    h.values["last_hpl_m"] = std::to_string(last_->integrity.horizontal_protection_level_m);
    h.values["last_vpl_m"] = std::to_string(last_->integrity.vertical_protection_level_m);
  }
  if (scans_ == 0) {
    h.level = HealthLevel::kWarn;
    h.reason = "no scan match yet";
  } else if (chose_none_ + no_state_ > 0) {
    h.level = HealthLevel::kWarn;
    h.reason = "scans without a usable solution";
  } else if (last_ && last_->integrity.alert()) {
    h.level = HealthLevel::kWarn;
    h.reason = "protection level above the alert limit";
  }
  return h;
}

mrpt::containers::yaml FdieArbitrator::defaultParams() const {
  return paramsToYaml(FdieArbitratorParams{});
}

}  // namespace ins_ndt_fdie
