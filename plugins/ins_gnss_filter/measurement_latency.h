/** @brief Latency of velocity-type measurements behind the IMU clock, estimated online. */
#pragma once

#include <ins_ndt_fdie/types.h>

#include <Eigen/Core>

#include <deque>
#include <optional>

namespace ins_ndt_fdie::ins {

/**
 * The running sum V(t) of the velocity increments of the strapdown propagation alone (NED;
 * the measurement updates are not in it). V(b) - V(a) is the change of velocity the IMU saw
 * over [a, b]: independent of what the filter did with the measurements, so it can tell when
 * a measured velocity describes (a filter that follows a late velocity has small innovations
 * whatever the latency).
 */
class PropagatedVelocityTrack {
 public:
  explicit PropagatedVelocityTrack(double span_s = 0.0) : span_s_(span_s) {}

  /** The propagation moved the velocity by `increment_ned` over the step ending at t. */
  void add(Time t, const Eigen::Vector3d& increment_ned);
  /** V(t), linear between the steps; none outside the span kept. */
  std::optional<Eigen::Vector3d> at(Time t) const;
  /** V(b) - V(a), none when either end is outside the span kept. */
  std::optional<Eigen::Vector3d> change(Time a, Time b) const;
  void reset();

 private:
  struct Sample {
    Time t;
    Eigen::Vector3d v;
  };
  double span_s_;
  std::deque<Sample> samples_;
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();
};

struct LatencyEstimatorParams {
  double max_latency_s = 0.5;  ///< searched over [0, max] ...
  double step_s = 0.01;        ///< ... on this grid
  double window_s = 60.0;      ///< pairs of measurements kept (the most recent)
  /** Each measurement is paired with the latest one at least min_pair_span_s older (a delay
   *  shows in the change over ~1 s, not over one 10 Hz step, where the noise hides it), and
   *  at most max_pair_interval_s older (none: no pair). */
  double min_pair_span_s = 0.9;
  double max_pair_interval_s = 2.0;
  int min_pairs = 20;  ///< fewer: no estimate
  /** An estimate whose standard deviation (from the curvature of the fit) is above this is not
   *  adopted: too little change of acceleration in the window to tell. */
  double max_sigma_s = 0.02;
  double solve_interval_s = 1.0;  ///< the fit is repeated at most this often
};

/**
 * A measurement y(t) = C v(t - tau) + noise of the vehicle's velocity v (C: rows of unit
 * vectors, e.g. the horizontal axes for a GNSS velocity or the direction of travel for a
 * speed) is tau late. Between two measurements ~1 s apart, y_k - y_j = C (V(t_k - tau) -
 * V(t_j - tau)) + c dt_k + noise, V the propagated velocity track, c a residual accelerometer
 * bias. tau is the grid point that minimises the squared residuals over the window (c solved
 * in closed form at each tau); its sigma comes from the curvature of that cost and the
 * residual scatter. Differences of measurements cancel any constant velocity
 * error; no filter state is needed.
 */
class LatencyEstimator {
 public:
  LatencyEstimator(const LatencyEstimatorParams& params, double initial_latency_s);

  /** Adds a measurement at t with its projection rows (same count as y). */
  void add(Time t, const Eigen::VectorXd& measured, const Eigen::MatrixXd& projection,
           const PropagatedVelocityTrack& track);
  /** The adopted latency: the initial value until an estimate passes max_sigma_s. */
  double latency_s() const { return latency_s_; }
  /** The last fit's sigma (infinite before the first fit). */
  double sigma_s() const { return sigma_s_; }
  int adoptions() const { return adoptions_; }

 private:
  struct Pair {
    Time t_from, t_to;
    Eigen::VectorXd measured_change;
    Eigen::MatrixXd projection;
  };
  /** Sum of squared residuals at latency tau (NaN when the track does not cover a pair). */
  double cost(double tau, const PropagatedVelocityTrack& track, int& dof) const;
  void solve(const PropagatedVelocityTrack& track);

  LatencyEstimatorParams params_;
  double latency_s_;
  double sigma_s_ = INFINITY;
  int adoptions_ = 0;
  struct Sample {
    Time t;
    Eigen::VectorXd y;
  };
  std::deque<Sample> recent_;  ///< the measurements of the last max_pair_interval_s
  std::deque<Pair> pairs_;
  Time last_solve_t_ = -1e300;
};

}  // namespace ins_ndt_fdie::ins
