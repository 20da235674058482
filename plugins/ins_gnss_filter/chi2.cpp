/** @brief Chi-square CDF via the regularized incomplete gamma function, quantile by Newton. */
#include "chi2.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ins_ndt_fdie::ins {
namespace {

// Series expansion, converges fast for x < a + 1 (Numerical Recipes 6.2).
double lowerGammaSeries(double a, double x) {
  double term = 1.0 / a;
  double sum = term;
  for (int n = 1; n < 1000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Continued fraction (modified Lentz) for the upper function Q(a, x), x >= a + 1.
double upperGammaContinuedFraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

double chi2Pdf(double x, int dof) {
  if (x <= 0.0) return 0.0;
  const double k = 0.5 * dof;
  return std::exp((k - 1.0) * std::log(x) - 0.5 * x - k * std::log(2.0) - std::lgamma(k));
}

}  // namespace

double regularizedLowerGamma(double a, double x) {
  if (x <= 0.0) return 0.0;
  if (x < a + 1.0) return lowerGammaSeries(a, x);
  return 1.0 - upperGammaContinuedFraction(a, x);
}

double chi2Cdf(double x, int dof) { return regularizedLowerGamma(0.5 * dof, 0.5 * x); }

double chi2Quantile(double probability, int dof) {
  if (!(probability > 0.0 && probability < 1.0) || dof < 1) {
    throw std::invalid_argument("chi2Quantile: probability must be in (0, 1) and dof >= 1");
  }
  // Wilson-Hilferty start: (X/k)^(1/3) is nearly normal. Normal quantile by bisection on erfc.
  double lo_z = -10.0, hi_z = 10.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo_z + hi_z);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < probability ? lo_z : hi_z) = mid;
  }
  const double z = 0.5 * (lo_z + hi_z);
  const double k = dof;
  const double c = 2.0 / (9.0 * k);
  double x = std::max(1e-8, k * std::pow(1.0 - c + z * std::sqrt(c), 3.0));

  // Bracketed Newton: the CDF is monotonic, so keep [lo, hi] and bisect when Newton leaves it.
  double lo = 0.0, hi = std::max(10.0 * x, 100.0 + 10.0 * k);
  for (int i = 0; i < 200; ++i) {
    const double f = chi2Cdf(x, dof) - probability;
    if (std::abs(f) < 1e-14) break;
    (f < 0.0 ? lo : hi) = x;
    const double pdf = chi2Pdf(x, dof);
    double next = pdf > 0.0 ? x - f / pdf : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) < 1e-12 * x) {
      x = next;
      break;
    }
    x = next;
  }
  return x;
}

}  // namespace ins_ndt_fdie::ins
