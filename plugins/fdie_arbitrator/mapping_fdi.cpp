/** @brief FDI for LiDAR mapping (paper §2.4.1, Fig. 6): height and roll of each NDT pose checked.
 */
#include "mapping_fdi.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace ins_ndt_fdie::fdie {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegPerRad = 180.0 / M_PI;

/** Everything one channel's decision needs, in the channel's unit (m or rad). */
struct ChannelCase {
  double ndt = 0.0, prior = 0.0;
  bool prior_usable = false;
  std::string prior_unusable_why;
  bool has_history = false;
  /** The last accepted (window-frame) value and the prior's value at that scan: the prior's
   *  change is measured from the latter, so an offset between the window's frame and the
   *  prior's cancels. */
  double last_accepted = 0.0, last_prior = 0.0, average = kNaN;
  int history_size = 0;
  double threshold = 0.0, compensation = 0.0;
  bool angular = false;  ///< differences wrapped; printed in degrees
};

double difference(const ChannelCase& c, double a, double b) {
  return c.angular ? wrapAngle(a - b) : a - b;
}

/** A channel value in its display unit: "0.5 m" or "2.4 deg". */
std::string valueText(const ChannelCase& c, double value) {
  return format("%.4g", c.angular ? value * kDegPerRad : value, 0.0) + (c.angular ? " deg" : " m");
}

FdiChannel decideChannel(const ChannelCase& c) {
  FdiChannel out;
  out.ndt_value = c.ndt;
  out.prior_value = c.prior;
  out.average = c.average;
  if (!c.has_history && !c.prior_usable) {
    out.branch = FdiBranch::kKept;
    out.reason = "no_history_prior_unusable";
    out.detail = "first scan and prior unusable (" + c.prior_unusable_why + "): kept unchecked";
    out.reference = out.ndt_change = out.prior_change = kNaN;
    out.output_value = c.ndt;
    return out;
  }
  out.reference = c.has_history ? c.last_accepted : c.prior;
  out.ndt_change = difference(c, c.ndt, out.reference);
  const double prior_reference = c.has_history ? c.last_prior : c.prior;
  out.prior_change = c.prior_usable ? difference(c, c.prior, prior_reference) : kNaN;
  const std::string ndt_text = "ndt change " + valueText(c, out.ndt_change) + " (threshold " +
                               valueText(c, c.threshold) + ")";
  if (std::abs(out.ndt_change) <= c.threshold) {
    out.branch = FdiBranch::kKept;
    out.reason = "within_threshold";
    out.output_value = c.ndt;
    out.detail = ndt_text + (c.has_history ? "" : ", no history: reference is the prior");
    return out;
  }
  if (c.prior_usable && std::abs(out.prior_change) <= c.threshold) {
    out.branch = FdiBranch::kReplacedByPrior;
    out.reason = c.has_history ? "ndt_beyond_prior_within" : "no_history_ndt_beyond";
    // The last accepted value moved by the prior's change: in the window's frame.
    out.output_value =
        c.angular ? wrapAngle(out.reference + out.prior_change) : out.reference + out.prior_change;
    out.detail = ndt_text + ", prior change " + valueText(c, out.prior_change) +
                 ": last accepted + prior change";
    return out;
  }
  // Both beyond (or no usable prior): the running average, moved toward the NDT value by at
  // most the compensation so that a real grade or banking, which the average lags, is followed.
  const double toward_ndt =
      std::clamp(difference(c, c.ndt, c.average), -c.compensation, c.compensation);
  out.branch = FdiBranch::kAveraged;
  out.output_value = c.angular ? wrapAngle(c.average + toward_ndt) : c.average + toward_ndt;
  if (c.prior_usable) {
    out.reason = "ndt_and_prior_beyond";
    out.detail = ndt_text + ", prior change " + valueText(c, out.prior_change);
  } else {
    out.reason = "ndt_beyond_prior_unusable";
    out.detail = ndt_text + ", prior unusable (" + c.prior_unusable_why + ")";
  }
  out.detail += format(": average of %g accepted values ", c.history_size, 0.0) +
                valueText(c, c.average) + ", compensation " + valueText(c, toward_ndt);
  return out;
}

}  // namespace

const char* toString(FdiBranch branch) {
  switch (branch) {
    case FdiBranch::kKept:
      return "kept";
    case FdiBranch::kReplacedByPrior:
      return "replaced_by_prior";
    case FdiBranch::kAveraged:
      return "averaged";
    case FdiBranch::kRejected:
      return "rejected";
  }
  return "unknown";
}

MappingFdiInput MappingFdiInput::from(const ScanMatch& match, const NavState& prior) {
  MappingFdiInput in;
  in.t = match.t;
  in.ndt_body_in_map = match.body_in_map;
  in.prior_body_in_map = match.prior_body_in_map;
  in.prior_covariance.setZero();
  in.prior_covariance.topLeftCorner<3, 3>() = prior.covariance.topLeftCorner<3, 3>();
  in.prior_covariance.topRightCorner<3, 3>() = prior.covariance.topRightCorner<3, 3>();
  in.prior_covariance.bottomLeftCorner<3, 3>() = prior.covariance.bottomLeftCorner<3, 3>();
  in.prior_covariance.bottomRightCorner<3, 3>() = prior.covariance.bottomRightCorner<3, 3>();
  return in;
}

MappingFdi::MappingFdi(const MappingFdiParams& params) : params_(params) {}

void MappingFdi::reset() { history_.clear(); }

bool MappingFdi::historyUsable(Time t) const {
  return !history_.empty() && t - history_.back().t <= params_.history_timeout_s;
}

MappingFdiResult MappingFdi::evaluate(const MappingFdiInput& input) const {
  MappingFdiResult result;
  result.t = input.t;
  const std::string prior_pose_problem = poseProblem(input.prior_body_in_map);
  if (prior_pose_problem.empty()) {
    result.has_corrected_pose = true;
    result.corrected_body_in_map = input.prior_body_in_map;
  }
  const std::string ndt_pose_problem = poseProblem(input.ndt_body_in_map);
  if (!std::isfinite(input.t)) {
    result.reason = "stamp_not_finite";
    return result;
  }
  if (!ndt_pose_problem.empty()) {
    result.reason = "ndt_pose_" + ndt_pose_problem;
    return result;
  }
  if (!history_.empty() && input.t <= history_.back().t) {
    result.reason = format("stamp_not_increasing: %.6f after %.6f", input.t, history_.back().t);
    return result;
  }

  const bool use_history = historyUsable(input.t);
  result.history_size = use_history ? static_cast<int>(history_.size()) : 0;
  // The prior's standard deviations (only when the std checks are on: NaN = unusable).
  double height_std = 0.0, roll_std = 0.0;
  if (prior_pose_problem.empty() &&
      (params_.max_prior_height_std_m > 0.0 || params_.max_prior_roll_std_deg > 0.0)) {
    const std::string covariance_problem = covarianceProblem(input.prior_covariance);
    if (!covariance_problem.empty()) {
      height_std = roll_std = kNaN;
    } else {
      height_std = std::sqrt(input.prior_covariance(2, 2));
      const Eigen::RowVector3d j = rollJacobianMapError(input.prior_body_in_map.linear());
      roll_std =
          std::sqrt((j * input.prior_covariance.bottomRightCorner<3, 3>() * j.transpose())(0, 0));
    }
  }
  result.height = decideHeight(input, use_history, height_std);
  result.roll = decideRoll(input, use_history, roll_std);

  result.valid = true;
  result.has_corrected_pose = true;
  result.reason = "ok";
  result.corrected_body_in_map = input.ndt_body_in_map;
  result.corrected_body_in_map.translation().z() = result.height.output_value;
  result.corrected_body_in_map.linear() =
      withRoll(input.ndt_body_in_map.linear(), result.roll.output_value);
  return result;
}

FdiChannel MappingFdi::decideHeight(const MappingFdiInput& input, bool use_history,
                                    double prior_std) const {
  ChannelCase c;
  c.ndt = input.ndt_body_in_map.translation().z();
  c.prior = input.prior_body_in_map.translation().z();
  c.threshold = params_.max_height_change_m;
  c.compensation = params_.height_compensation_m;
  c.prior_unusable_why = priorUnusableWhy(
      poseProblem(input.prior_body_in_map), input.prior_covariance, prior_std,
      params_.max_prior_height_std_m,
      format("prior height std %.4g m > %.4g m", prior_std, params_.max_prior_height_std_m));
  c.prior_usable = c.prior_unusable_why.empty();
  if (use_history) {
    c.has_history = true;
    c.history_size = static_cast<int>(history_.size());
    c.last_accepted = history_.back().height_m;
    c.last_prior = history_.back().prior_height_m;
    double sum = 0.0;
    for (const auto& a : history_) sum += a.height_m;
    c.average = sum / history_.size();
  }
  return decideChannel(c);
}

FdiChannel MappingFdi::decideRoll(const MappingFdiInput& input, bool use_history,
                                  double prior_std) const {
  ChannelCase c;
  c.angular = true;
  c.ndt = rollOf(input.ndt_body_in_map.linear());
  c.threshold = params_.max_roll_change_deg / kDegPerRad;
  c.compensation = params_.roll_compensation_deg / kDegPerRad;
  const std::string pose_problem = poseProblem(input.prior_body_in_map);
  const double max_std_rad = params_.max_prior_roll_std_deg / kDegPerRad;
  c.prior = pose_problem.empty() ? rollOf(input.prior_body_in_map.linear()) : kNaN;
  c.prior_unusable_why =
      priorUnusableWhy(pose_problem, input.prior_covariance, prior_std, max_std_rad,
                       format("prior roll std %.4g deg > %.4g deg", prior_std * kDegPerRad,
                              params_.max_prior_roll_std_deg));
  c.prior_usable = c.prior_unusable_why.empty();
  if (use_history) {
    c.has_history = true;
    c.history_size = static_cast<int>(history_.size());
    c.last_accepted = history_.back().roll_rad;
    c.last_prior = history_.back().prior_roll_rad;
    // The arithmetic mean, taken of the wrapped offsets from the last value so that a history
    // straddling +-180 deg does not average to 0.
    double sum_offsets = 0.0;
    for (const auto& a : history_) sum_offsets += wrapAngle(a.roll_rad - c.last_accepted);
    c.average = wrapAngle(c.last_accepted + sum_offsets / history_.size());
  }
  return decideChannel(c);
}

bool MappingFdi::commit(Time t, const Eigen::Isometry3d& accepted_body_in_map) {
  return commit(t, accepted_body_in_map, accepted_body_in_map);
}

bool MappingFdi::commit(Time t, const Eigen::Isometry3d& accepted_body_in_map,
                        const Eigen::Isometry3d& prior_body_in_map) {
  if (!std::isfinite(t) || !poseProblem(accepted_body_in_map).empty()) return false;
  if (!history_.empty() && t <= history_.back().t) return false;
  // An unusable prior pose is recorded as the accepted one (its change is then not usable
  // next scan only if the next prior is unusable too).
  const Eigen::Isometry3d& prior =
      poseProblem(prior_body_in_map).empty() ? prior_body_in_map : accepted_body_in_map;
  if (!historyUsable(t)) history_.clear();
  history_.push_back({t, accepted_body_in_map.translation().z(),
                      rollOf(accepted_body_in_map.linear()), prior.translation().z(),
                      rollOf(prior.linear())});
  while (static_cast<int>(history_.size()) > params_.average_window_scans) history_.pop_front();
  return true;
}

MappingFdiResult MappingFdi::update(const MappingFdiInput& input) {
  MappingFdiResult result = evaluate(input);
  if (result.valid) commit(input.t, result.corrected_body_in_map, input.prior_body_in_map);
  return result;
}

}  // namespace ins_ndt_fdie::fdie
