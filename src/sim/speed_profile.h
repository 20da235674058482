/** @brief Smooth speed profile along the route: C2 arc length s(t) from phases of smoothsteps. */
#pragma once

#include <vector>

namespace ins_ndt_fdie::sim {

/** Arc length and its time derivatives at one instant. */
struct Motion {
  double s_m = 0.0, speed_mps = 0.0, accel_mps2 = 0.0, jerk_mps3 = 0.0;
};

/** A speed limit over an arc-length interval, or (v = 0, dwell) a stop at s_start. */
struct SpeedConstraint {
  double s_start_m = 0.0, s_end_m = 0.0;
  double max_speed_mps = 0.0;
  double dwell_s = -1.0;  ///< >= 0: a stop at s_start_m held this long
};

/**
 * Each phase changes speed from v0 to v1 with v = v0 + dv (10u^3 - 15u^4 + 6u^5), u = tau / T:
 * acceleration and jerk are continuous and zero at phase ends (so are the suspension pitch
 * and its rate), and s(t) is an exact polynomial the IMU model differentiates analytically.
 * T = max(1.875 |dv| / a_max, sqrt(5.77 |dv| / j_max)) bounds acceleration and jerk (the
 * jerk bound keeps small speed corrections from jolting the suspension pitch). Phases are
 * planned between
 * constraint breakpoints with forward/backward reachability passes, like a trapezoidal
 * planner with smooth corners.
 */
class SpeedProfile {
 public:
  SpeedProfile() = default;
  /** Drives [0, total_length_m] from standstill to standstill. */
  SpeedProfile(double total_length_m, const std::vector<SpeedConstraint>& constraints,
               double max_accel_mps2, double max_jerk_mps3, double initial_static_s,
               double final_static_s);

  Motion at(double t) const;
  double duration() const { return phases_.empty() ? 0.0 : phases_.back().t0 + phases_.back().T; }
  /** The first time the vehicle reaches arc length s (bisection on the monotone s(t)). */
  double timeAtS(double s_m) const;

 private:
  struct Phase {
    double t0, T, s0, v0, v1;
  };
  void addPhase(double T, double v0, double v1);
  void planInterval(double length_m, double v_start, double v_end, double v_limit);
  /** Duration of a change v0 -> v1 within the acceleration and jerk limits. */
  double transitionTime(double v0, double v1) const;
  double transitionDistance(double v0, double v1) const;
  /** The speed closest to v_cap that one transition from v0 reaches within length_m. */
  double reachableSpeed(double v0, double length_m, double v_cap) const;

  std::vector<Phase> phases_;
  double s_end_m_ = 0.0;
  double max_accel_mps2_ = 1.0, max_jerk_mps3_ = 1.0;
};

}  // namespace ins_ndt_fdie::sim
