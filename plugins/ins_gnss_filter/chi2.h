/** @brief Chi-square distribution: CDF and quantile (for the innovation gate of paper eq. 12). */
#pragma once

namespace ins_ndt_fdie::ins {

/** Regularized lower incomplete gamma function P(a, x), a > 0, x >= 0. */
double regularizedLowerGamma(double a, double x);

/** P(X <= x) for X ~ chi2(dof). */
double chi2Cdf(double x, int dof);

/**
 * The x with chi2Cdf(x, dof) = probability, to ~1e-10 relative (Wilson-Hilferty start,
 * safeguarded Newton). E.g. chi2Quantile(0.99, 3) = 11.3449. probability in (0, 1), dof >= 1.
 */
double chi2Quantile(double probability, int dof);

}  // namespace ins_ndt_fdie::ins
