/**
 * @brief Protection levels by solution separation over sub-filters (ARAIM-style, per axis).
 *
 * The primary filter uses every measurement class; sub-filter j runs on the same data without
 * one class (e.g. ins_gnss_fi = INS/GNSS without LiDAR). Following the solution-separation
 * formulation of Brenner (1996, "Integrated GPS/inertial fault detection availability",
 * Navigation 43(2)) for a bank of Kalman filters and the ARAIM user algorithm of Blanch et al.
 * (2012, "Advanced RAIM user algorithm description", ION GNSS; 2015, IEEE TAES 51(1)), per axis
 * q with unit vector u (lateral, longitudinal = along the primary's heading, vertical, heading):
 *
 *   fault-free:   PL_0 = K_ff sigma_0,            sigma_0^2 = u' P_0 u,  K_ff = Q2(I / (N+1))
 *   fault in j:   PL_j = T_j + K_md,j sigma_j,    sigma_j^2 = u' P_j u,  K_md,j = Q2(I / ((N+1)
 * p_j)) test:         |u'(x_j - x_0)| <= T_j = K_fa sigma_dj,                K_fa = Q2(C / N) PL =
 * max(PL_0, max_j PL_j)
 *
 * Q2(p) is the two-sided Gaussian quantile (P(|z| > Q2(p)) = p), I the integrity risk and C the
 * continuity (false alert) risk of one axis and epoch, p_j the prior probability of a fault in
 * the class sub-filter j excludes (K_md,j = 0 when I/(N+1) >= p_j: that mode needs no
 * monitoring). sigma_dj^2 = u'(P_j - P_0)u, the separation's variance for nested filters on one
 * data stream (Brenner 1996); where that is not positive (the primary is not the better-informed
 * filter along u) the independent-filter value u'(P_j + P_0)u is used. The bound holds whatever
 * sigma_dj is: under a fault in class j the sub-filter is fault-free, so a primary error of
 * more than T_j + K_md sigma_j needs either a separation above T_j (detected: alert) or a
 * sub-filter error beyond K_md sigma_j (probability I/(N+1)/p_j). sigma_dj only sets the
 * false-alert rate. The bound assumes honest covariances; with none of the sub-filters it is
 * the covariance-scaled fault-free level alone.
 */
#pragma once

#include <ins_ndt_fdie/types.h>

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace ins_ndt_fdie::integrity {

/** Axes of the protection levels. */
enum Axis : int { kLateral = 0, kLongitudinal = 1, kVertical = 2, kHeading = 3 };
constexpr int kAxisCount = 4;

/** Position (map ENU) and heading (rad, from east counter-clockwise) of one epoch, with the
 *  covariance of [east, north, up, heading]. */
struct PoseEstimate {
  Eigen::Vector3d position_enu_m = Eigen::Vector3d::Zero();
  double heading_rad = 0.0;
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();
};

/** "" if usable, else not_finite | not_symmetric | not_positive_definite. */
std::string covarianceProblem(const Eigen::Matrix4d& covariance);

/** The pose estimate of a NavState (heading variance = the attitude error about up); nullopt
 *  with `problem` set when the state or its covariance is unusable. */
std::optional<PoseEstimate> poseEstimateOf(const NavState& state, std::string& problem);

/** Two-sided Gaussian quantile: K with P(|z| > K) = tail_probability, in (0, 1]. */
double twoSidedGaussianQuantile(double tail_probability);

/** Risks of one axis and one epoch. */
struct RiskBudget {
  double integrity_risk = 1e-7;   ///< probability of an error above the PL without an alert
  double continuity_risk = 1e-5;  ///< probability of a false alert (all separation tests)
};

struct ProtectionLevels {
  std::array<double, kAxisCount> level{};             ///< [m, m, m, rad]
  std::array<double, kAxisCount> fault_free_level{};  ///< PL_0
  std::array<bool, kAxisCount> separation_exceeded{};
  /** |u'(x_j - x_0)| / sigma_dj per sub-filter j and axis, before any inflation: the samples
   *  of the consistency factor (consistency_inflation.h). */
  std::vector<std::array<double, kAxisCount>> normalized_separation;
  int detecting_sub_filter = -1;    ///< index of the first sub-filter whose test failed
  double largest_test_ratio = 0.0;  ///< max_j,q |separation| / T_j (> 1: detected)
  bool faultDetected() const { return detecting_sub_filter >= 0; }
};

/** Computes the levels per epoch; the K factors are fixed at construction. */
class SolutionSeparation {
 public:
  /** @param fault_priors p_j of each sub-filter's excluded class, in (0, 1]. Throws
   *  std::invalid_argument on risks outside (0, 1). */
  SolutionSeparation(const RiskBudget& budget, std::vector<double> fault_priors);

  /** sub_filters[j] is the epoch of the sub-filter with fault_priors[j]; sizes must match.
   *  inflation[q] (>= 1) scales every sigma of axis q (sigma_0, sigma_j, sigma_dj): the
   *  covariances taken as too small by inflation^2 (consistency_inflation.h). */
  ProtectionLevels compute(const PoseEstimate& primary,
                           const std::vector<PoseEstimate>& sub_filters,
                           const std::array<double, kAxisCount>& inflation = {1.0, 1.0, 1.0,
                                                                              1.0}) const;

  double faultFreeK() const { return k_fault_free_; }
  double falseAlertK() const { return k_false_alert_; }
  double missedDetectionK(size_t j) const { return k_missed_detection_.at(j); }

 private:
  double k_fault_free_ = 0.0, k_false_alert_ = 0.0;
  std::vector<double> k_missed_detection_;
};

/** Unit vectors of the four axes in [east, north, up, heading] for a heading (rad). */
std::array<Eigen::Vector4d, kAxisCount> axisDirections(double heading_rad);

}  // namespace ins_ndt_fdie::integrity
