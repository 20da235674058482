/** @brief Moré–Thuente line search: safeguarded cubic/quadratic interpolation of the step. */
#include "more_thuente.h"

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie {
namespace {

/** The uncertainty interval [stx, sty] and the trial step of dcstep (MINPACK-2). */
struct Interval {
  double stx, fx, dx;  // best step so far
  double sty, fy, dy;  // other end point
  bool bracketed = false;
};

double max3(double a, double b, double c) { return std::max(a, std::max(b, c)); }

/** Minimiser of the cubic through (u, fu, du) and (v, fv, dv), the form dcstep uses. */
double cubicStep(double u, double fu, double du, double v, double fv, double dv) {
  const double theta = 3.0 * (fu - fv) / (v - u) + du + dv;
  const double s = max3(std::abs(theta), std::abs(du), std::abs(dv));
  const double discriminant = (theta / s) * (theta / s) - (du / s) * (dv / s);
  double gamma = s * std::sqrt(std::max(0.0, discriminant));  // >= 0 but for rounding
  if (v < u) gamma = -gamma;
  const double p = (gamma - du) + theta;
  const double q = ((gamma - du) + gamma) + dv;
  return u + (p / q) * (v - u);
}

/** One dcstep: updates the interval with the trial (stp, fp, dp) and returns the next trial. */
double nextStep(Interval& in, double stp, double fp, double dp, double stpmin, double stpmax) {
  const double sgnd = dp * (in.dx / std::abs(in.dx));
  double stpf;
  if (fp > in.fx) {  // case 1: higher value, the minimum is bracketed
    const double stpc = cubicStep(in.stx, in.fx, in.dx, stp, fp, dp);
    const double stpq =
        in.stx + ((in.dx / ((in.fx - fp) / (stp - in.stx) + in.dx)) / 2.0) * (stp - in.stx);
    stpf = std::abs(stpc - in.stx) < std::abs(stpq - in.stx) ? stpc : stpc + (stpq - stpc) / 2.0;
    in.bracketed = true;
  } else if (sgnd < 0.0) {  // case 2: lower value, derivatives of opposite sign
    const double stpc = cubicStep(stp, fp, dp, in.stx, in.fx, in.dx);
    const double stpq = stp + (dp / (dp - in.dx)) * (in.stx - stp);
    stpf = std::abs(stpc - stp) > std::abs(stpq - stp) ? stpc : stpq;
    in.bracketed = true;
  } else if (std::abs(dp) < std::abs(in.dx)) {  // case 3: derivative decreases in magnitude
    const double theta = 3.0 * (in.fx - fp) / (stp - in.stx) + in.dx + dp;
    const double s = max3(std::abs(theta), std::abs(in.dx), std::abs(dp));
    double gamma = s * std::sqrt(std::max(0.0, (theta / s) * (theta / s) - (in.dx / s) * (dp / s)));
    if (stp > in.stx) gamma = -gamma;
    const double p = (gamma - dp) + theta;
    const double q = (gamma + (in.dx - dp)) + gamma;
    const double r = p / q;
    double stpc;
    if (r < 0.0 && gamma != 0.0) {
      stpc = stp + r * (in.stx - stp);
    } else {
      stpc = stp > in.stx ? stpmax : stpmin;
    }
    const double stpq = stp + (dp / (dp - in.dx)) * (in.stx - stp);
    if (in.bracketed) {
      stpf = std::abs(stpc - stp) < std::abs(stpq - stp) ? stpc : stpq;
      stpf = stp > in.stx ? std::min(stp + 0.66 * (in.sty - stp), stpf)
                          : std::max(stp + 0.66 * (in.sty - stp), stpf);
    } else {
      stpf = std::abs(stpc - stp) > std::abs(stpq - stp) ? stpc : stpq;
      stpf = std::clamp(stpf, stpmin, stpmax);
    }
  } else if (in.bracketed) {  // case 4: derivative does not decrease, bracketed
    stpf = cubicStep(stp, fp, dp, in.sty, in.fy, in.dy);
  } else {
    stpf = stp > in.stx ? stpmax : stpmin;
  }
  if (fp > in.fx) {
    in.sty = stp, in.fy = fp, in.dy = dp;
  } else {
    if (sgnd < 0.0) in.sty = in.stx, in.fy = in.fx, in.dy = in.dx;
    in.stx = stp, in.fx = fp, in.dx = dp;
  }
  return stpf;
}

}  // namespace

bool wolfeConditionsHold(const LineSample& at_zero, const LineSample& trial,
                         const MoreThuenteParams& params) {
  if (!(at_zero.slope < 0.0) || !std::isfinite(trial.value) || !std::isfinite(trial.slope))
    return false;
  const double gtest = params.sufficient_decrease * at_zero.slope;
  const bool decreased_enough = trial.value <= at_zero.value + trial.step * gtest;
  return decreased_enough && (std::abs(trial.slope) <= params.curvature * (-at_zero.slope) ||
                              (trial.step == params.step_max && trial.slope <= gtest));
}

LineSearchOutcome moreThuenteSearch(const std::function<LineSample(double)>& evaluate,
                                    const LineSample& at_zero, double initial_step,
                                    const MoreThuenteParams& params) {
  LineSearchOutcome outcome;
  outcome.accepted = at_zero;
  if (!(at_zero.slope < 0.0)) return outcome;
  const double finit = at_zero.value, ginit = at_zero.slope;
  const double gtest = params.sufficient_decrease * ginit;
  const double stpmin = params.step_min, stpmax = params.step_max;
  double width = stpmax - stpmin, width1 = 2.0 * width;
  Interval in{0.0, finit, ginit, 0.0, finit, ginit, false};
  bool stage1 = true;
  double stp = std::clamp(initial_step, stpmin, stpmax);
  double stmin = 0.0, stmax = stp + 4.0 * stp;

  while (outcome.evaluations < params.max_evaluations) {
    const LineSample s = evaluate(stp);
    ++outcome.evaluations;
    if (!std::isfinite(s.value) || !std::isfinite(s.slope)) break;
    if (s.value < outcome.accepted.value) outcome.accepted = s;
    const double ftest = finit + stp * gtest;
    if (stage1 && s.value <= ftest && s.slope >= 0.0) stage1 = false;
    const bool decreased_enough = s.value <= ftest;
    if (wolfeConditionsHold(at_zero, LineSample{stp, s.value, s.slope}, params)) {
      outcome.accepted = s;
      outcome.satisfied = true;
      return outcome;
    }
    if (stp == stpmin && (!decreased_enough || s.slope >= gtest)) break;
    if (in.bracketed &&
        (stp <= stmin || stp >= stmax || stmax - stmin <= params.interval_tolerance * stmax)) {
      break;  // rounding errors or a bracket narrower than the tolerance
    }
    if (stage1 && s.value <= in.fx && s.value > ftest) {
      // Modified function psi(a) = phi(a) - phi(0) - mu a phi'(0) until a decrease is found.
      Interval m{in.stx,      in.fx - in.stx * gtest, in.dx - gtest,
                 in.sty,      in.fy - in.sty * gtest, in.dy - gtest,
                 in.bracketed};
      stp = nextStep(m, stp, s.value - stp * gtest, s.slope - gtest, stmin, stmax);
      in = {m.stx,        m.fx + m.stx * gtest, m.dx + gtest, m.sty, m.fy + m.sty * gtest,
            m.dy + gtest, m.bracketed};
    } else {
      stp = nextStep(in, stp, s.value, s.slope, stmin, stmax);
    }
    if (in.bracketed) {
      if (std::abs(in.sty - in.stx) >= 0.66 * width1) stp = in.stx + 0.5 * (in.sty - in.stx);
      width1 = width;
      width = std::abs(in.sty - in.stx);
      stmin = std::min(in.stx, in.sty);
      stmax = std::max(in.stx, in.sty);
    } else {
      stmin = stp + 1.1 * (stp - in.stx);
      stmax = stp + 4.0 * (stp - in.stx);
    }
    stp = std::clamp(stp, stpmin, stpmax);
    if (in.bracketed &&
        (stp <= stmin || stp >= stmax || stmax - stmin <= params.interval_tolerance * stmax)) {
      stp = in.stx;
    }
  }
  return outcome;
}

}  // namespace ins_ndt_fdie
