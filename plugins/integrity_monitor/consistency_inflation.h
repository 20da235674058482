/**
 * @brief Covariance inflation from the observed solution separations (an online CDF overbound).
 *
 * Solution-separation levels (protection_levels.h) bound the error only if the filters'
 * covariances are honest. Simulated and real drives show them overconfident (position NEES
 * 75-148 instead of 3: time-correlated GNSS errors fused as white). ARAIM separates the
 * covariance used for integrity (sigma_int, an overbound of the error distribution) from the
 * one used for accuracy and continuity (sigma_acc), and sets sigma_int by overbounding the
 * observed errors: DeCleene (2000, "Defining pseudorange integrity - overbounding", ION GPS)
 * requires a Gaussian whose CDF tails lie above the error's; Rife, Pullen, Enge and Pervan
 * (2006, "Paired overbounding for nonideal LAAS and WAAS error distributions", IEEE TAES
 * 42(4)) fit it at the core of the observed distribution. Here the observed quantity is the
 * separation of a sub-filter from the primary, which needs no truth: if every filter's
 * covariance is too small by one factor (P_true = lambda^2 P, the common-scale model of
 * variance-component estimation and covariance matching), the separation's covariance is too
 * small by the same factor, so the normalized separations z = |u'(x_j - x_0)| / sigma_dj of
 * the recent past are samples of |N(0, lambda^2)|.
 *
 * lambda is the smallest factor for which N(0, lambda^2) overbounds the window's samples at
 * every quantile level p of kOverboundLevels the window resolves (at least kTailSamples
 * samples above it): lambda = max(1, max_p quantile_p(z) / Q2(1 - p)), Q2 the two-sided
 * Gaussian quantile. Samples are taken once per sample_interval_s (consecutive epochs of a
 * filter are strongly correlated) over the last window_s. With fewer than min_samples, no
 * factor is claimed (estimated() false). The factor never goes below 1 (no deflation).
 *
 * Limits: the tails beyond the 99th percentile are extrapolated as Gaussian; an error shared
 * by the primary and every sub-filter does not show in any separation; a factor that differs
 * between filters is estimated for the difference only.
 */
#pragma once

#include <ins_ndt_fdie/types.h>

#include <deque>
#include <utility>

namespace ins_ndt_fdie::integrity {

struct ConsistencyParams {
  double window_s = 120.0;         ///< [s] separations kept
  double sample_interval_s = 1.0;  ///< [s] one separation taken per this interval
  int min_samples = 20;            ///< fewer: no factor claimed
  double max_factor = 1000.0;      ///< the factor's cap
};

/** The overbound factor of one axis and one sub-filter's separation. */
class ConsistencyInflation {
 public:
  /** Throws std::invalid_argument on non-positive intervals or min_samples < 1. */
  explicit ConsistencyInflation(const ConsistencyParams& params);

  /** One normalized separation |d| / sigma_d at t (non-finite or negative: ignored). Epochs
   *  closer than sample_interval_s to the last sample taken are skipped. */
  void add(Time t, double normalized_separation);

  bool estimated() const { return static_cast<int>(samples_.size()) >= params_.min_samples; }
  /** lambda >= 1 (1 while not estimated). */
  double factor() const { return factor_; }
  size_t samples() const { return samples_.size(); }

 private:
  void update();

  ConsistencyParams params_;
  std::deque<std::pair<Time, double>> samples_;
  double factor_ = 1.0;
};

/** The smallest lambda >= 1 with N(0, lambda^2) above the samples of |z| at the resolved
 *  quantile levels (see the file comment); 1 for fewer than one level's samples. */
double overboundFactor(std::vector<double> abs_normalized);

}  // namespace ins_ndt_fdie::integrity
