/** @brief FdieArbitrator plugin: per scan, the FDE's choice of INS/GNSS or NDT (paper §2.4.2). */
#pragma once

#include <ins_ndt_fdie/plugin_base.h>

#include "odometry_fde.h"

#include <deque>
#include <map>
#include <optional>
#include <string>

namespace ins_ndt_fdie {

struct FdieArbitratorParams {
  std::string solution_name = "ndt_fde";
  std::string nav_state_source = "";   ///< NavStateEvent source to follow ("" = any)
  std::string scan_match_source = "";  ///< ScanMatchEvent source to follow ("" = any)
  double state_buffer_s = 5.0;         ///< [s] NavStates kept to find the one at a scan's time
  fdie::OdometryFdeParams fde;

  template <class V>
  void visit(V& v) {
    v.text("solution_name", solution_name);
    v.text("nav_state_source", nav_state_source);
    v.text("scan_match_source", scan_match_source);
    v.number("state_buffer_s", state_buffer_s, 0.1, 600.0);
    v.section("fde", fde);
  }
};

/**
 * The INS/GNSS state at t: interpolated between the bracketing states (position, velocity
 * linear, attitude slerp, covariance of the nearer one). Outside the buffer's span, the nearest
 * state (its own stamp kept, so the FDE sees the offset) if at most max_offset_s away, else none.
 */
std::optional<NavState> navStateAt(const std::deque<NavState>& states, Time t, double max_offset_s);

/**
 * Observes the INS/GNSS NavStates and the NDT matcher's ScanMatch results; per scan, the
 * OdometryFde decides between the INS/GNSS state at the scan time and the NDT pose and the
 * choice is published as NavSolution(solution_name) (nothing when neither is usable).
 * The mapping FDI is not here: it has to act inside the matcher, before the scan enters its
 * window (see the branch report).
 */
class FdieArbitrator : public PluginBase {
  DEFINE_MRPT_OBJECT(FdieArbitrator, ins_ndt_fdie)

 public:
  void initialize(const mrpt::containers::yaml& params, const PipelineContext& context) override;
  HealthReport health() const override;
  mrpt::containers::yaml defaultParams() const override;
  /** The decision of the last scan (for tests and diagnostics). */
  const std::optional<fdie::OdometryFdeResult>& lastResult() const { return last_; }

 protected:
  void onNavState(const NavStateEvent& e) override;
  void onScanMatch(const ScanMatchEvent& e) override;

 private:
  FdieArbitratorParams params_;
  std::optional<fdie::OdometryFde> fde_;
  std::deque<NavState> states_;
  std::optional<fdie::OdometryFdeResult> last_;
  size_t scans_ = 0, chose_ndt_ = 0, chose_ins_ = 0, chose_none_ = 0, no_state_ = 0;
  size_t integrity_alerts_ = 0, nav_states_out_of_order_ = 0;
  std::map<std::string, size_t> reasons_;
};

}  // namespace ins_ndt_fdie
