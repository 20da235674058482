/** @brief IMU generator: trajectory -> body FLU specific force and rate with grade errors. */
#pragma once

#include "kinematic_trajectory.h"

#include <ins_ndt_fdie/imu_grades.h>

#include <ins_ndt_fdie/geodesy.h>
#include <ins_ndt_fdie/types.h>

#include <cstdint>
#include <random>
#include <vector>

namespace ins_ndt_fdie::sim {

struct ImuGeneratorParams {
  double rate_hz = 100.0;
  /** The simulated sensor's error figures (its own; the filter's tuning is separate). */
  ins::ImuGrade errors = ins::tacticalGradePwrPak7();
  bool white_noise = true;       ///< velocity / angle random walk
  bool bias_instability = true;  ///< first-order Gauss-Markov in-run bias
  bool turn_on_bias = true;      ///< constant bias drawn once
  bool scale_factor = true;      ///< constant scale factor drawn once
  uint64_t seed = 1;

  /** All error switches off: the exact IMU of the trajectory. */
  static ImuGeneratorParams noiseFree(double rate_hz);
};

/** The errors the generator applied at the last sample (body FLU), for checks. */
struct ImuErrorTruth {
  Eigen::Vector3d accel_bias_flu_mps2 = Eigen::Vector3d::Zero();  ///< turn-on + in-run
  Eigen::Vector3d gyro_bias_flu_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();
};

/**
 * Exact kinematics with the mechanization's Earth model (WGS84, the same normal-gravity
 * function along the ellipsoid normal): in ECEF, f = a + 2 w_ie x v - g and w_ib = w_eb +
 * C_e^b w_ie, with map-frame quantities rotated by the datum's ENU axes.
 * Errors: measured = (1 + scale) .* true + turn-on bias + GM bias + white noise.
 */
class ImuGenerator {
 public:
  ImuGenerator(const Geodetic& datum, const ImuGeneratorParams& params);

  /** The error-free sample of a trajectory state. */
  ImuSample idealSample(const TrajectorySample& truth) const;
  /** A sample with errors; Gauss-Markov states advance by the time since the previous call. */
  ImuSample sample(const TrajectorySample& truth);
  /** Samples at rate_hz over [t0, t1] (t0 + k / rate). */
  std::vector<ImuSample> generate(const KinematicTrajectory& trajectory, Time t0, Time t1);

  const ImuErrorTruth& errors() const { return errors_; }

 private:
  Eigen::Vector3d gaussian3(double sigma);

  ImuGeneratorParams params_;
  ins::ImuErrorSigmasSi sigmas_;
  Eigen::Vector3d datum_ecef_m_;
  Eigen::Matrix3d ecef_from_map_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d accel_turn_on_ = Eigen::Vector3d::Zero(), gyro_turn_on_ = accel_turn_on_;
  Eigen::Vector3d accel_gauss_markov_ = accel_turn_on_, gyro_gauss_markov_ = accel_turn_on_;
  ImuErrorTruth errors_;
  Time last_t_ = 0.0;
  bool has_last_ = false;
};

}  // namespace ins_ndt_fdie::sim
