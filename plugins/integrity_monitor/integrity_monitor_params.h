/** @brief Parameters of the integrity monitor: solutions, risk budgets, alert-limit sets. */
#pragma once

#include <string>
#include <vector>

namespace ins_ndt_fdie::integrity {

/** Alert limits of one road type (Reid et al. 2019, "Localization requirements for autonomous
 *  vehicles", SAE J. CAV 2(3), passenger vehicles). */
struct AlertLimits {
  double lateral_m = 0.0;
  double longitudinal_m = 0.0;
  double vertical_m = 0.0;
  double heading_deg = 0.0;
};

/** local_street: lateral and longitudinal 0.29 m, attitude 0.5 deg; the vertical limit comes
 *  from the separation of road levels (bridges, overpasses), not the road type, so it is the
 *  freeway's 1.30 m. freeway: lateral 0.57, longitudinal 1.40, vertical 1.30 m, attitude 1.5 deg.
 *  Throws std::invalid_argument for another name. */
AlertLimits alertLimitsByName(const std::string& name);
const std::vector<std::string>& alertLimitSetNames();

struct IntegrityMonitorParams {
  std::string solution_name = "ins_gnss_lidar";         ///< the primary solution the levels bound
  std::string lidar_excluded_solution = "ins_gnss_fi";  ///< sub-filter without LiDAR ("": none)
  std::string gnss_excluded_solution;                   ///< sub-filter without GNSS ("": none)
  std::string alert_limits = "local_street";            ///< local_street | freeway
  double integrity_risk_per_epoch = 1e-7;               ///< per axis: error > PL without an alert
  double continuity_risk_per_epoch = 1e-5;  ///< per axis: false alerts of the separation tests
  double lidar_fault_prior = 1e-3;  ///< per epoch, a fault the LiDAR aiding hides in the primary
  double gnss_fault_prior = 1e-3;   ///< per epoch, a GNSS fault the filter's gate missed
  double max_time_offset_s = 0.02;  ///< [s] a sub-filter epoch farther from the primary's: missing
  /** Scale the sigmas by the overbound factor of the recent separations
   *  (consistency_inflation.h); an epoch before the factor is estimated is unavailable. */
  bool consistency_inflation = true;
  double consistency_window_s = 120.0;         ///< [s] separations the factor is fitted to
  double consistency_sample_interval_s = 1.0;  ///< [s] one separation taken per this
  int consistency_min_samples = 20;            ///< fewer: no level claimed
  /** While this plugin (a filter) has its GNSS locked out (gnss_lockout_event.h), the epoch
   *  is alerted: the filter's position then rests on INS and LiDAR alone, and a lock-out is
   *  also how a filter that took a wrong position keeps rejecting the right fixes. "": no
   *  alert (the lock-outs are still events). */
  std::string gnss_lockout_source = "ins_gnss_lidar";
  bool write_csv = true;  ///< DIR/integrity_<solution_name>.csv
  /** The CSV's file name in the output folder ("": integrity_<solution_name>.csv), for a
   *  second monitor of the same solution with other sub-filters. */
  std::string csv_file_name;

  template <class V>
  void visit(V& v) {
    v.text("solution_name", solution_name);
    v.text("lidar_excluded_solution", lidar_excluded_solution);
    v.text("gnss_excluded_solution", gnss_excluded_solution);
    v.choice("alert_limits", alert_limits, alertLimitSetNames());
    v.number("integrity_risk_per_epoch", integrity_risk_per_epoch, 1e-15, 0.1);
    v.number("continuity_risk_per_epoch", continuity_risk_per_epoch, 1e-15, 0.1);
    v.number("lidar_fault_prior", lidar_fault_prior, 1e-15, 1.0);
    v.number("gnss_fault_prior", gnss_fault_prior, 1e-15, 1.0);
    v.number("max_time_offset_s", max_time_offset_s, 0.0, 1.0);
    v.boolean("consistency_inflation", consistency_inflation);
    v.number("consistency_window_s", consistency_window_s, 1.0, 1e5);
    v.number("consistency_sample_interval_s", consistency_sample_interval_s, 0.01, 1e3);
    v.integer("consistency_min_samples", consistency_min_samples, 1, 100000);
    v.text("gnss_lockout_source", gnss_lockout_source);
    v.boolean("write_csv", write_csv);
    v.text("csv_file_name", csv_file_name);
  }
};

}  // namespace ins_ndt_fdie::integrity
