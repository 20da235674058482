/** @brief One epoch's IntegrityStatus from the primary and sub-filter states: levels, alerts. */
#pragma once

#include "consistency_inflation.h"
#include "integrity_monitor_params.h"
#include "protection_levels.h"

#include <ins_ndt_fdie/types.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ins_ndt_fdie::integrity {

/** A sub-filter of the monitor: the solution it publishes and the fault prior of its class. */
struct SubFilterSpec {
  std::string solution;
  std::string excluded_class;  ///< lidar | gnss
  double fault_prior = 1e-3;
};

/** The sub-filters the params name, in a fixed order (LiDAR-excluded first). */
std::vector<SubFilterSpec> subFilterSpecs(const IntegrityMonitorParams& params);

/**
 * Levels from SolutionSeparation, compared with the alert-limit set. An unusable primary
 * state or a missing or unusable sub-filter state gives an unavailable epoch with alerts and
 * the problem as reason (counted by reason): without that sub-filter its fault mode is not
 * covered, so no level is claimed. With consistency_inflation, every sigma of an axis is
 * scaled by the largest overbound factor of that axis' separations over the earlier epochs
 * (consistency_inflation.h); before each is estimated the epoch is unavailable
 * (consistency_not_estimated). An epoch during a GNSS lock-out of the primary is alerted
 * (gnss_locked_out), its levels computed as usual.
 */
class IntegrityEvaluator {
 public:
  explicit IntegrityEvaluator(const IntegrityMonitorParams& params);

  /** sub_states[j] belongs to specs()[j]; nullopt: the sub-filter had no epoch in time.
   *  Epochs in time order (the consistency factors learn from each). */
  IntegrityStatus evaluate(const NavState& primary,
                           const std::vector<std::optional<NavState>>& sub_states,
                           bool gnss_locked_out = false);
  /** The factors the last evaluated epoch used, per axis (1: none). */
  const std::array<double, kAxisCount>& inflation() const { return inflation_; }

  const std::vector<SubFilterSpec>& specs() const { return specs_; }
  const AlertLimits& limits() const { return limits_; }
  const SolutionSeparation& separation() const { return separation_; }
  /** Unavailable epochs by reason (bad input included). */
  const std::map<std::string, size_t>& skips() const { return skips_; }

 private:
  IntegrityStatus unavailable(IntegrityStatus status, const std::string& reason) const;
  void applyLevels(const ProtectionLevels& levels, IntegrityStatus& status) const;
  /** The factors for this epoch; false while one is not estimated yet. */
  bool consistencyFactors(std::array<double, kAxisCount>& factors) const;
  void learnConsistency(Time t, const ProtectionLevels& levels);

  IntegrityMonitorParams params_;
  std::vector<SubFilterSpec> specs_;
  AlertLimits limits_;
  SolutionSeparation separation_;
  std::vector<std::vector<ConsistencyInflation>> consistency_;  ///< [sub-filter][axis]
  std::array<double, kAxisCount> inflation_{1.0, 1.0, 1.0, 1.0};
  mutable std::map<std::string, size_t> skips_;
};

}  // namespace ins_ndt_fdie::integrity
