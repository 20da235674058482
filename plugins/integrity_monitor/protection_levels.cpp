/** @brief Solution-separation protection levels (see protection_levels.h for the equations). */
#include "protection_levels.h"

#include <Eigen/Cholesky>

#include <cmath>
#include <stdexcept>

namespace ins_ndt_fdie::integrity {
namespace {

double wrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }

/** [east, north, up, heading] of b minus a, the heading difference wrapped to (-pi, pi]. */
Eigen::Vector4d difference(const PoseEstimate& b, const PoseEstimate& a) {
  Eigen::Vector4d d;
  d.head<3>() = b.position_enu_m - a.position_enu_m;
  d(3) = wrapAngle(b.heading_rad - a.heading_rad);
  return d;
}

void requireProbability(double p, const std::string& what) {
  if (!(p > 0.0 && p < 1.0))
    throw std::invalid_argument("SolutionSeparation: " + what + " must be in (0, 1), got " +
                                std::to_string(p));
}

}  // namespace

std::string covarianceProblem(const Eigen::Matrix4d& covariance) {
  if (!covariance.allFinite()) return "not_finite";
  if (!covariance.isApprox(covariance.transpose(), 1e-9)) return "not_symmetric";
  const Eigen::LLT<Eigen::Matrix4d> llt(covariance);
  if (llt.info() != Eigen::Success || (covariance.diagonal().array() <= 0.0).any())
    return "not_positive_definite";
  return "";
}

std::optional<PoseEstimate> poseEstimateOf(const NavState& state, std::string& problem) {
  if (!state.position_enu_m.allFinite() || !state.attitude.coeffs().allFinite()) {
    problem = "state_not_finite";
    return std::nullopt;
  }
  PoseEstimate out;
  out.position_enu_m = state.position_enu_m;
  const Eigen::Vector3d forward = state.attitude.normalized() * Eigen::Vector3d::UnitX();
  out.heading_rad = std::atan2(forward.y(), forward.x());
  const std::array<int, kAxisCount> rows = {0, 1, 2, 8};  // position, attitude error about up
  for (int i = 0; i < kAxisCount; ++i)
    for (int j = 0; j < kAxisCount; ++j) out.covariance(i, j) = state.covariance(rows[i], rows[j]);
  problem = covarianceProblem(out.covariance);
  if (!problem.empty()) {
    problem = "covariance_" + problem;
    return std::nullopt;
  }
  return out;
}

double twoSidedGaussianQuantile(double tail_probability) {
  if (!(tail_probability > 0.0 && tail_probability <= 1.0))
    throw std::invalid_argument("twoSidedGaussianQuantile: probability must be in (0, 1], got " +
                                std::to_string(tail_probability));
  double lo = 0.0, hi = 40.0;  // erfc(40 / sqrt 2) ~ 1e-350: below any double probability
  for (int i = 0; i < 200 && hi - lo > 1e-13; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erfc(mid / std::sqrt(2.0)) > tail_probability ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::array<Eigen::Vector4d, kAxisCount> axisDirections(double heading_rad) {
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  return {Eigen::Vector4d(-s, c, 0.0, 0.0), Eigen::Vector4d(c, s, 0.0, 0.0),
          Eigen::Vector4d(0.0, 0.0, 1.0, 0.0), Eigen::Vector4d(0.0, 0.0, 0.0, 1.0)};
}

SolutionSeparation::SolutionSeparation(const RiskBudget& budget, std::vector<double> fault_priors) {
  requireProbability(budget.integrity_risk, "integrity_risk");
  requireProbability(budget.continuity_risk, "continuity_risk");
  const double modes = static_cast<double>(fault_priors.size() + 1);
  const double per_mode = budget.integrity_risk / modes;
  k_fault_free_ = twoSidedGaussianQuantile(per_mode);
  if (!fault_priors.empty())
    k_false_alert_ =
        twoSidedGaussianQuantile(budget.continuity_risk / static_cast<double>(fault_priors.size()));
  for (double prior : fault_priors) {
    if (!(prior > 0.0 && prior <= 1.0))
      throw std::invalid_argument("SolutionSeparation: a fault prior must be in (0, 1], got " +
                                  std::to_string(prior));
    k_missed_detection_.push_back(per_mode >= prior ? 0.0
                                                    : twoSidedGaussianQuantile(per_mode / prior));
  }
}

ProtectionLevels SolutionSeparation::compute(
    const PoseEstimate& primary, const std::vector<PoseEstimate>& sub_filters,
    const std::array<double, kAxisCount>& inflation) const {
  if (sub_filters.size() != k_missed_detection_.size())
    throw std::invalid_argument(
        "SolutionSeparation::compute: " + std::to_string(sub_filters.size()) + " sub-filters for " +
        std::to_string(k_missed_detection_.size()) + " fault priors");
  for (double factor : inflation)
    if (!(factor >= 1.0) || !std::isfinite(factor))
      throw std::invalid_argument(
          "SolutionSeparation::compute: an inflation factor must be a "
          "finite number >= 1, got " +
          std::to_string(factor));
  ProtectionLevels out;
  out.normalized_separation.assign(sub_filters.size(), {});
  const auto axes = axisDirections(primary.heading_rad);
  for (int q = 0; q < kAxisCount; ++q) {
    const Eigen::Vector4d& u = axes[q];
    const double sigma_0 = inflation[q] * std::sqrt(u.dot(primary.covariance * u));
    out.fault_free_level[q] = out.level[q] = k_fault_free_ * sigma_0;
    for (size_t j = 0; j < sub_filters.size(); ++j) {
      const PoseEstimate& sub = sub_filters[j];
      const double separation = std::abs(u.dot(difference(sub, primary)));
      const double sigma_j = inflation[q] * std::sqrt(u.dot(sub.covariance * u));
      double separation_variance = u.dot((sub.covariance - primary.covariance) * u);
      if (separation_variance <= 0.0)
        separation_variance = u.dot((sub.covariance + primary.covariance) * u);
      out.normalized_separation[j][q] = separation / std::sqrt(separation_variance);
      const double threshold = k_false_alert_ * inflation[q] * std::sqrt(separation_variance);
      out.level[q] = std::max(out.level[q], threshold + k_missed_detection_[j] * sigma_j);
      const double ratio = separation / threshold;
      out.largest_test_ratio = std::max(out.largest_test_ratio, ratio);
      if (ratio > 1.0) {
        out.separation_exceeded[q] = true;
        if (out.detecting_sub_filter < 0) out.detecting_sub_filter = static_cast<int>(j);
      }
    }
  }
  return out;
}

}  // namespace ins_ndt_fdie::integrity
