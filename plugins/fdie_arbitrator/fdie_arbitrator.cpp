/** @brief FdieArbitrator plugin: per scan, the FDE's choice of INS/GNSS or NDT (paper §2.4.2). */
#include "fdie_arbitrator.h"

#include <ins_ndt_fdie/config.h>

#include <cmath>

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
}

void FdieArbitrator::onNavState(const NavStateEvent& e) {
  if (!params_.nav_state_source.empty() && e.source != params_.nav_state_source) return;
  if (!states_.empty() && !(e.state.t > states_.back().t)) {  // out of order: counted, ignored
    ++nav_states_out_of_order_;
    return;
  }
  states_.push_back(e.state);
  while (states_.front().t < e.state.t - params_.state_buffer_s) states_.pop_front();
}

void FdieArbitrator::onScanMatch(const ScanMatchEvent& e) {
  if (!params_.scan_match_source.empty() && e.source != params_.scan_match_source) return;
  if (!fde_) return;  // not initialized
  ++scans_;
  const std::optional<NavState> ins = navStateAt(states_, e.match.t, params_.fde.max_time_offset_s);
  if (!ins) {
    ++no_state_;
    ++reasons_["no_nav_state"];
    return;
  }
  last_ = fde_->evaluate(*ins, e.match);
  const fdie::OdometryFdeResult& r = *last_;
  ++reasons_[r.reason];
  if (r.integrity.alert()) ++integrity_alerts_;
  if (r.choice == fdie::FdeChoice::kNone) {
    ++chose_none_;
    return;
  }
  (r.choice == fdie::FdeChoice::kInsGnssLidar ? chose_ndt_ : chose_ins_)++;
  // The accepted registration, for the plugins that fuse it (the LiDAR-aided filter).
  if (r.choice == fdie::FdeChoice::kInsGnssLidar) publishEvent(ScanMatchEvent(name(), e.match));
  NavSolution out;
  out.solution = params_.solution_name;
  out.state = r.solution;
  out.state.t = e.match.t;
  out.has_velocity = true;
  out.has_attitude = true;
  publishEvent(NavSolutionEvent(out));
}

HealthReport FdieArbitrator::health() const {
  HealthReport h;
  h.values["scans"] = std::to_string(scans_);
  h.values["chose_ins_gnss_lidar"] = std::to_string(chose_ndt_);
  h.values["chose_ins_gnss"] = std::to_string(chose_ins_);
  h.values["chose_none"] = std::to_string(chose_none_);
  h.values["scans_without_nav_state"] = std::to_string(no_state_);
  h.values["nav_states_out_of_order"] = std::to_string(nav_states_out_of_order_);
  h.values["integrity_alerts"] = std::to_string(integrity_alerts_);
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
