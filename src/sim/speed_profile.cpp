/** @brief Speed profile planning (limits, stops, reachability) and exact evaluation. */
#include "speed_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace ins_ndt_fdie::sim {
namespace {
// A quintic smoothstep change v0 -> v1 over T peaks at 1.875 dv / T in acceleration and at
// sqrt(3) / 0.3 dv / T^2 in jerk; it covers (v0 + v1) / 2 * T.
constexpr double kAccelPeak = 1.875;
constexpr double kJerkPeak = 5.773502691896258;
}  // namespace

double SpeedProfile::transitionTime(double v0, double v1) const {
  const double dv = std::abs(v1 - v0);
  return std::max(kAccelPeak * dv / max_accel_mps2_, std::sqrt(kJerkPeak * dv / max_jerk_mps3_));
}

double SpeedProfile::transitionDistance(double v0, double v1) const {
  return 0.5 * (v0 + v1) * transitionTime(v0, v1);
}

double SpeedProfile::reachableSpeed(double v0, double length_m, double v_cap) const {
  if (v_cap <= v0 || transitionDistance(v0, v_cap) <= length_m) return v_cap;
  double lo = v0, hi = v_cap;  // the distance grows with the target speed: bisect
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (transitionDistance(v0, mid) <= length_m ? lo : hi) = mid;
  }
  return lo;
}

void SpeedProfile::addPhase(double T, double v0, double v1) {
  if (T <= 0.0) return;
  const double t0 = duration();
  double s0 = 0.0;
  if (!phases_.empty()) {
    const Phase& last = phases_.back();
    s0 = last.s0 + 0.5 * (last.v0 + last.v1) * last.T;
  }
  phases_.push_back({t0, T, s0, v0, v1});
}

void SpeedProfile::planInterval(double length_m, double v_start, double v_end, double v_limit) {
  if (length_m <= 0.0) return;
  // The highest peak whose rise and fall fit the interval (feasible at max(v_start, v_end)
  // thanks to the reachability passes).
  const auto fits = [&](double v) {
    return transitionDistance(v_start, v) + transitionDistance(v, v_end) <= length_m;
  };
  double lo = std::max(v_start, v_end), v_peak = std::max(lo, v_limit);
  if (!fits(v_peak)) {
    double hi = v_peak;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (fits(mid) ? lo : hi) = mid;
    }
    v_peak = lo;
  }
  const double cruise_m =
      length_m - transitionDistance(v_start, v_peak) - transitionDistance(v_peak, v_end);
  addPhase(transitionTime(v_start, v_peak), v_start, v_peak);
  if (cruise_m > 1e-9 && v_peak > 1e-9) addPhase(cruise_m / v_peak, v_peak, v_peak);
  addPhase(transitionTime(v_peak, v_end), v_peak, v_end);
}

SpeedProfile::SpeedProfile(double total_length_m, const std::vector<SpeedConstraint>& constraints,
                           double max_accel_mps2, double max_jerk_mps3, double initial_static_s,
                           double final_static_s)
    : s_end_m_(total_length_m), max_accel_mps2_(max_accel_mps2), max_jerk_mps3_(max_jerk_mps3) {
  // Breakpoints split [0, L] into intervals of constant limit; stops are breakpoints with v = 0.
  std::map<double, double> dwell_at;  // s -> dwell [s]
  std::vector<double> cuts = {0.0, total_length_m};
  for (const auto& c : constraints) {
    if (c.dwell_s >= 0.0) {
      dwell_at[std::clamp(c.s_start_m, 0.0, total_length_m)] = c.dwell_s;
      cuts.push_back(std::clamp(c.s_start_m, 0.0, total_length_m));
    } else {
      cuts.push_back(std::clamp(c.s_start_m, 0.0, total_length_m));
      cuts.push_back(std::clamp(c.s_end_m, 0.0, total_length_m));
    }
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end(),
                         [](double a, double b) { return std::abs(a - b) < 1e-9; }),
             cuts.end());
  const size_t n = cuts.size() - 1;
  std::vector<double> limit(n, std::numeric_limits<double>::infinity());
  for (size_t k = 0; k < n; ++k) {
    const double mid = 0.5 * (cuts[k] + cuts[k + 1]);
    for (const auto& c : constraints)
      if (c.dwell_s < 0.0 && mid >= c.s_start_m && mid <= c.s_end_m)
        limit[k] = std::min(limit[k], c.max_speed_mps);
  }
  // Boundary speeds, then the reachability passes (what one transition can reach in L).
  std::vector<double> v(n + 1, 0.0);
  for (size_t k = 1; k < n; ++k) {
    const bool stop = dwell_at.count(cuts[k]) > 0;
    v[k] = stop ? 0.0 : std::min(limit[k - 1], limit[k]);
  }
  for (size_t k = 0; k < n; ++k) v[k + 1] = reachableSpeed(v[k], cuts[k + 1] - cuts[k], v[k + 1]);
  for (size_t k = n; k-- > 0;) v[k] = reachableSpeed(v[k + 1], cuts[k + 1] - cuts[k], v[k]);

  addPhase(initial_static_s, 0.0, 0.0);
  for (size_t k = 0; k < n; ++k) {
    if (k > 0 && dwell_at.count(cuts[k])) addPhase(dwell_at[cuts[k]], 0.0, 0.0);
    planInterval(cuts[k + 1] - cuts[k], v[k], v[k + 1], limit[k]);
  }
  addPhase(final_static_s, 0.0, 0.0);
  if (phases_.empty()) addPhase(1e-3, 0.0, 0.0);
}

Motion SpeedProfile::at(double t) const {
  Motion m;
  if (phases_.empty()) return m;
  auto it = std::upper_bound(phases_.begin(), phases_.end(), t,
                             [](double t, const Phase& p) { return t < p.t0; });
  const Phase& p = it == phases_.begin() ? phases_.front() : *std::prev(it);
  const double tau = std::clamp(t - p.t0, 0.0, p.T), u = tau / p.T, dv = p.v1 - p.v0;
  const double u2 = u * u, u3 = u2 * u;
  m.s_m = p.s0 + p.v0 * tau + dv * p.T * u3 * u * (2.5 - 3.0 * u + u2);
  m.speed_mps = p.v0 + dv * u3 * (10.0 - 15.0 * u + 6.0 * u2);
  m.accel_mps2 = dv / p.T * 30.0 * u2 * (1.0 - u) * (1.0 - u);
  m.jerk_mps3 = (t - p.t0 > p.T) ? 0.0 : dv / (p.T * p.T) * 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u);
  return m;
}

double SpeedProfile::timeAtS(double s_m) const {
  double lo = 0.0, hi = duration();
  if (at(hi).s_m < s_m) return hi;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (at(mid).s_m >= s_m ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace ins_ndt_fdie::sim
