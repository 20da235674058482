/** @brief Moré–Thuente line search (1994, MINPACK-2 dcsrch/dcstep) for the NDT Newton steps. */
#pragma once

#include <functional>

namespace ins_ndt_fdie {

/** phi(step) and phi'(step) of the function along the search direction. */
struct LineSample {
  double step = 0.0;
  double value = 0.0;
  double slope = 0.0;
};

struct MoreThuenteParams {
  double sufficient_decrease = 1e-4;  ///< mu: phi(a) <= phi(0) + mu a phi'(0) (PCL, Magnusson)
  double curvature = 0.9;             ///< eta: |phi'(a)| <= eta |phi'(0)| (lenient, Newton-like)
  double step_min = 1e-6;
  double step_max = 1.0;  ///< the (already clamped) Newton step is the longest step tried
  double interval_tolerance = 1e-4;  ///< relative width of the bracket that ends the search
  int max_evaluations = 10;
};

struct LineSearchOutcome {
  LineSample accepted;     ///< the Wolfe point, else the lowest value seen (may be step 0)
  bool satisfied = false;  ///< strong Wolfe conditions (or sufficient decrease at step_max)
  int evaluations = 0;
};

/**
 * The search's acceptance test of one trial: sufficient decrease and strong curvature, or at
 * step_max sufficient decrease with a slope still below mu phi'(0). A caller that has already
 * evaluated a trial step (e.g. the full Newton step, with more than the search needs) uses it
 * to skip the search; moreThuenteSearch accepts a trial exactly when this is true.
 */
bool wolfeConditionsHold(const LineSample& at_zero, const LineSample& trial,
                         const MoreThuenteParams& params);

/**
 * Finds a step satisfying the strong Wolfe conditions, starting at `initial_step`.
 * `at_zero.slope` must be negative (a descent direction); otherwise nothing is evaluated.
 */
LineSearchOutcome moreThuenteSearch(const std::function<LineSample(double)>& evaluate,
                                    const LineSample& at_zero, double initial_step,
                                    const MoreThuenteParams& params);

}  // namespace ins_ndt_fdie
