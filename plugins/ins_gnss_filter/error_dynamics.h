/** @brief Error-state dynamics F, noise G Qc G^T and the accumulated transition Phi. */
#pragma once

#include "ins_state.h"
#include "strapdown.h"

namespace ins_ndt_fdie::ins {

/** Sensor-error processes: first-order Gauss-Markov, or random walk (no decay, same density). */
enum class SensorErrorProcess { kGaussMarkov, kRandomWalk };

/** Continuous-time process noise and sensor-error correlation, SI units. */
struct ProcessNoise {
  double accel_noise_density_mps2_per_sqrt_hz = 0.0;  ///< velocity random walk
  double gyro_noise_density_radps_per_sqrt_hz = 0.0;  ///< angle random walk
  double accel_bias_sigma_mps2 = 0.0;                 ///< GM steady-state sigma
  double accel_bias_time_constant_s = 3600.0;
  double gyro_bias_sigma_radps = 0.0;
  double gyro_bias_time_constant_s = 3600.0;
  double accel_scale_sigma = 0.0;
  double gyro_scale_sigma = 0.0;
  double scale_time_constant_s = 3600.0;
  double speed_scale_random_walk_per_sqrt_s = 0.0;  ///< 0: constant vehicle-speed scale
  /** Correlated GNSS error: correlation time [s] (0: not modelled, the states are inert) and
   *  steady-state variance per NED axis [m²] (set from each fix's reported covariance). */
  double gnss_error_time_constant_s = 0.0;
  Eigen::Vector3d gnss_error_variance_ned_m2 = Eigen::Vector3d::Zero();
  SensorErrorProcess process = SensorErrorProcess::kGaussMarkov;
};

/**
 * Diagonal of the continuous noise G Qc G^T [per second]. White accel and gyro noise enter
 * through -C_b^n; for equal per-axis densities C q I C^T = q I, so the matrix is diagonal.
 * Gauss-Markov driving noise: q = 2 sigma² / tau.
 */
ErrorVector continuousNoiseDiagonal(const ProcessNoise& noise);
/** The correlated GNSS error's driving noise density 2 variance / tau per NED axis (0: off). */
Eigen::Vector3d gnssErrorNoiseDensity(const ProcessNoise& noise);

/** The non-trivial 3x3 blocks of the error dynamics F (error_dynamics.cpp). */
struct ErrorDynamicsBlocks {
  Eigen::Matrix3d rr, vr, vv, v_att, v_accel_bias, v_accel_scale;
  Eigen::Matrix3d att_r, att_v, att_att, att_gyro_bias, att_gyro_scale;
};

/** F linearized at the state after a strapdown step, with that step's mean rates. */
ErrorDynamicsBlocks errorDynamicsBlocks(const InsState& state, const StrapdownStepInfo& step);

/**
 * Accumulates the transition over several IMU steps (the covariance propagation interval):
 * S = sum F_k dt_k (eleven 3x3 block additions per IMU step), and at the end of the interval
 * Phi = I + S + S²/2 (one block-sparse product). This is exp(integral of F) to second order;
 * it neglects the variation of F inside the interval (commutator terms, O(T² dF/dt)) and the
 * S³/6 term, which makes chained couplings (gyro bias -> attitude -> velocity -> position)
 * exact to ~1/n² over n intervals, where the plain product of (I + F dt) errs by ~k/n.
 * F is the linearized dynamics of the error state of ins_state.h (dr NED, dv, phi, ba, bg,
 * sa, sg, k).
 */
class TransitionAccumulator {
 public:
  explicit TransitionAccumulator(const ProcessNoise& noise) : noise_(noise) { reset(); }

  void reset();
  /** Adds one strapdown step, linearized at the state after the step. */
  void addStep(const InsState& state, const StrapdownStepInfo& step);

  /** Phi of the accumulated interval (identity when empty). */
  CovarianceMatrix phi() const;
  double durationSeconds() const { return duration_s_; }
  int stepCount() const { return step_count_; }

 private:
  /** S * m for the block-sparse S of the accumulated interval. */
  CovarianceMatrix multiplyByIntegratedF(const CovarianceMatrix& m) const;

  ProcessNoise noise_;
  ErrorDynamicsBlocks integrated_;  ///< sum of F dt over the interval, block by block
  double duration_s_ = 0.0;
  int step_count_ = 0;
};

}  // namespace ins_ndt_fdie::ins
