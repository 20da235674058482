/** @brief Strapdown mechanization in local-level NED (Earth rate, transport rate, gravity). */
#pragma once

#include "ins_state.h"

#include <Eigen/Core>

#include <array>

namespace ins_ndt_fdie::ins {

/** IMU rates in body FRD at one instant (raw or compensated). */
struct ImuRatesFrd {
  Time t = 0.0;
  Eigen::Vector3d specific_force_frd_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_rate_frd_radps = Eigen::Vector3d::Zero();
};

/** Removes bias and scale factor: true = (measured - bias) ./ (1 + scale). */
ImuRatesFrd compensateImu(const ImuRatesFrd& raw, const ImuErrors& errors);

/** Rates at time t, linearly interpolated between two samples (t clamped to [a.t, b.t]). */
ImuRatesFrd interpolateRates(const ImuRatesFrd& a, const ImuRatesFrd& b, Time t);

/**
 * The IMU input of one integration step [start.t, end.t]: instantaneous rates at both ends
 * (for the second-order coning / sculling terms) and the mean rates over the step (integral
 * / dt, the first-order increments).
 */
struct ImuStep {
  ImuRatesFrd start;
  ImuRatesFrd end;
  Eigen::Vector3d mean_specific_force_frd_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_angular_rate_frd_radps = Eigen::Vector3d::Zero();
  double dt() const { return end.t - start.t; }
};

/** A step with rates varying linearly between its ends (mean = average). */
ImuStep linearImuStep(const ImuRatesFrd& start, const ImuRatesFrd& end);
/** Bias / scale compensation of a whole step (the compensation is affine, so means commute). */
ImuStep compensateImuStep(const ImuStep& raw, const ImuErrors& errors);

/**
 * Keeps the last three IMU samples (instantaneous rates, as in ROS messages) and builds the
 * input of any step inside the latest sample interval. Default: rates linear between the two
 * latest samples (trapezoidal means). Optional (`quadratic`): the parabola through three
 * evenly spaced samples and its exact integrals, which removes the dt³ w''/12 per-step
 * truncation of the trapezoid: smaller drift where the rate changes smoothly, at the cost of a
 * slightly larger noise gain. Uneven spacing, gaps or steps
 * that start before the previous sample always use the linear model.
 */
class ImuSampleInterpolator {
 public:
  void push(const ImuRatesFrd& sample);
  void reset() { count_ = 0; }
  bool empty() const { return count_ == 0; }
  const ImuRatesFrd& latest() const { return samples_[2]; }
  /** Rates at t (clamped to the latest interval). */
  ImuRatesFrd ratesAt(Time t) const;
  /** The (uncompensated) input of the step [a, b]. */
  ImuStep step(Time a, Time b) const;
  bool quadratic = false;
  /** Longest sample interval the quadratic model is used over. */
  double max_quadratic_interval_s = 0.05;

 private:
  bool quadraticUsable(Time a) const;
  std::array<ImuRatesFrd, 3> samples_{};  ///< oldest first; samples_[2] is the latest
  int count_ = 0;
};

/** What one step used, for the error-state transition matrix of the same interval. */
struct StrapdownStepInfo {
  double dt_s = 0.0;
  Eigen::Vector3d mean_specific_force_frd_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_angular_rate_frd_radps = Eigen::Vector3d::Zero();
};

/**
 * Integrates `state` over one compensated step. The increments carry the second-order coning
 * term (dt²/12) w0 x w1 and the rotation + sculling terms 1/2 dtheta x dv +
 * (dt²/12)(w0 x f1 + f0 x w1) of a linear rate model (exact for it); velocity, position and
 * attitude use Earth rate, transport rate and gravity at the mid-point (Shin 2005, KF-GINS
 * style). Returns the mean rates for the covariance propagation.
 */
StrapdownStepInfo strapdownStep(const ImuStep& step, InsState& state);

}  // namespace ins_ndt_fdie::ins
