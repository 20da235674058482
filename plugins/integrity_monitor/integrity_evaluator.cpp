/** @brief IntegrityEvaluator: protection levels of an epoch against the alert limits. */
#include "integrity_evaluator.h"

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie::integrity {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

std::vector<double> priorsOf(const std::vector<SubFilterSpec>& specs) {
  std::vector<double> priors;
  for (const SubFilterSpec& s : specs) priors.push_back(s.fault_prior);
  return priors;
}

}  // namespace

std::vector<SubFilterSpec> subFilterSpecs(const IntegrityMonitorParams& params) {
  std::vector<SubFilterSpec> specs;
  if (!params.lidar_excluded_solution.empty())
    specs.push_back({params.lidar_excluded_solution, "lidar", params.lidar_fault_prior});
  if (!params.gnss_excluded_solution.empty())
    specs.push_back({params.gnss_excluded_solution, "gnss", params.gnss_fault_prior});
  return specs;
}

IntegrityEvaluator::IntegrityEvaluator(const IntegrityMonitorParams& params)
    : params_(params),
      specs_(subFilterSpecs(params)),
      limits_(alertLimitsByName(params.alert_limits)),
      separation_({params.integrity_risk_per_epoch, params.continuity_risk_per_epoch},
                  priorsOf(specs_)) {
  const ConsistencyParams consistency{params.consistency_window_s,
                                      params.consistency_sample_interval_s,
                                      params.consistency_min_samples};
  if (params.consistency_inflation)
    consistency_.assign(specs_.size(), std::vector<ConsistencyInflation>(
                                           kAxisCount, ConsistencyInflation(consistency)));
}

bool IntegrityEvaluator::consistencyFactors(std::array<double, kAxisCount>& factors) const {
  factors.fill(1.0);
  bool estimated = true;
  for (const auto& per_axis : consistency_)
    for (int q = 0; q < kAxisCount; ++q) {
      estimated = estimated && per_axis[q].estimated();
      factors[q] = std::max(factors[q], per_axis[q].factor());
    }
  return estimated;
}

void IntegrityEvaluator::learnConsistency(Time t, const ProtectionLevels& levels) {
  for (size_t j = 0; j < consistency_.size(); ++j)
    for (int q = 0; q < kAxisCount; ++q)
      consistency_[j][q].add(t, levels.normalized_separation[j][q]);
}

IntegrityStatus IntegrityEvaluator::unavailable(IntegrityStatus status,
                                                const std::string& reason) const {
  status.available = false;
  status.horizontal_alert = status.vertical_alert = true;
  status.reason = reason;
  ++skips_[reason];
  return status;
}

IntegrityStatus IntegrityEvaluator::evaluate(const NavState& primary,
                                             const std::vector<std::optional<NavState>>& sub_states,
                                             bool gnss_locked_out) {
  IntegrityStatus status;
  status.t = primary.t;
  status.solution = params_.solution_name;
  status.lateral_alert_limit_m = limits_.lateral_m;
  status.longitudinal_alert_limit_m = limits_.longitudinal_m;
  status.horizontal_alert_limit_m = std::hypot(limits_.lateral_m, limits_.longitudinal_m);
  status.vertical_alert_limit_m = limits_.vertical_m;
  status.heading_alert_limit_deg = limits_.heading_deg;
  std::string problem;
  const std::optional<PoseEstimate> x0 = poseEstimateOf(primary, problem);
  if (!x0) return unavailable(status, "primary_" + problem);
  std::vector<PoseEstimate> subs;
  for (size_t j = 0; j < specs_.size(); ++j) {
    if (j >= sub_states.size() || !sub_states[j])
      return unavailable(status, "sub_filter_missing:" + specs_[j].solution);
    const std::optional<PoseEstimate> xj = poseEstimateOf(*sub_states[j], problem);
    if (!xj) return unavailable(status, "sub_filter_" + problem + ":" + specs_[j].solution);
    subs.push_back(*xj);
  }
  const bool estimated = consistencyFactors(inflation_);
  const ProtectionLevels levels = separation_.compute(*x0, subs, inflation_);
  learnConsistency(primary.t, levels);
  applyLevels(levels, status);
  if (gnss_locked_out) return unavailable(status, "gnss_locked_out");
  if (!estimated && !status.fault_detected) return unavailable(status, "consistency_not_estimated");
  return status;
}

void IntegrityEvaluator::applyLevels(const ProtectionLevels& levels, IntegrityStatus& s) const {
  s.lateral_protection_level_m = levels.level[kLateral];
  s.longitudinal_protection_level_m = levels.level[kLongitudinal];
  s.horizontal_protection_level_m = std::hypot(levels.level[kLateral], levels.level[kLongitudinal]);
  s.vertical_protection_level_m = levels.level[kVertical];
  s.heading_protection_level_deg = levels.level[kHeading] * kRadToDeg;
  s.fault_detected = levels.faultDetected();
  if (s.fault_detected) s.detected_by = specs_[levels.detecting_sub_filter].solution;
  const bool horizontal_ok = s.lateral_protection_level_m <= limits_.lateral_m &&
                             s.longitudinal_protection_level_m <= limits_.longitudinal_m;
  const bool vertical_ok = s.vertical_protection_level_m <= limits_.vertical_m;
  s.available = horizontal_ok && vertical_ok && !s.fault_detected;
  s.horizontal_alert = !horizontal_ok || s.fault_detected;
  s.vertical_alert = !vertical_ok || s.fault_detected;
  s.reason = s.fault_detected ? "fault_detected" : s.available ? "ok" : "pl_exceeds_al";
}

}  // namespace ins_ndt_fdie::integrity
