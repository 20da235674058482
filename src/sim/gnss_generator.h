/** @brief GNSS generator: white noise, multipath, NLOS jumps, outages, reported covariance. */
#pragma once

#include "kinematic_trajectory.h"

#include <ins_ndt_fdie/geodesy.h>
#include <ins_ndt_fdie/types.h>

#include <GeographicLib/LocalCartesian.hpp>

#include <cstdint>
#include <random>
#include <vector>

namespace ins_ndt_fdie::sim {

/** A window [start, start + duration) without any GNSS output. */
struct TimeWindow {
  Time start_s = 0.0;
  double duration_s = 0.0;
  bool contains(Time t) const { return t >= start_s && t < start_s + duration_s; }
};

/** A scheduled NLOS episode: a constant position offset while it lasts. */
struct NlosEvent {
  TimeWindow window;
  Eigen::Vector3d offset_enu_m = Eigen::Vector3d::Zero();
};

struct GnssGeneratorParams {
  double rate_hz = 10.0;
  std::vector<double> lever_arm_imu_to_gnss_m = {0.0, 0.0, 0.0};  ///< body FLU
  GnssFixStatus status = GnssFixStatus::kSingle;
  double white_sigma_horizontal_m = 0.5;
  double white_sigma_vertical_m = 1.0;
  double multipath_sigma_horizontal_m = 0.0;  ///< first-order Gauss-Markov, steady state
  double multipath_sigma_vertical_m = 0.0;
  double multipath_time_constant_s = 30.0;
  double nlos_probability_per_epoch = 0.0;  ///< random NLOS episodes
  double nlos_jump_m = 20.0;                ///< horizontal offset magnitude of an episode
  double nlos_duration_s = 5.0;
  std::vector<NlosEvent> scheduled_nlos;
  std::vector<TimeWindow> outages;
  /** What the receiver reports (often overconfident: smaller than the real error). */
  bool report_covariance = true;
  double reported_sigma_horizontal_m = 0.5;
  double reported_sigma_vertical_m = 1.0;
  double velocity_white_sigma_mps = 0.05;
  double reported_velocity_sigma_mps = 0.05;
  uint64_t seed = 2;
};

/** One GNSS epoch and what was done to it. */
struct GnssEpoch {
  GnssFix fix;
  GnssVelocity velocity;
  Eigen::Vector3d true_antenna_enu_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_error_enu_m = Eigen::Vector3d::Zero();
  bool nlos = false;
};

class GnssGenerator {
 public:
  GnssGenerator(const Geodetic& datum, const GnssGeneratorParams& params);

  /** Epochs at rate_hz over [t0, t1], outages left out. */
  std::vector<GnssEpoch> generate(const KinematicTrajectory& trajectory, Time t0, Time t1);
  /** One epoch at truth.t, the error processes advanced by dt (for lazy, per-epoch callers). */
  GnssEpoch step(const TrajectorySample& truth, double dt) { return epoch(truth, dt); }

 private:
  GnssEpoch epoch(const TrajectorySample& truth, double dt);
  Eigen::Vector3d gaussianEnu(double sigma_horizontal, double sigma_vertical);

  GnssGeneratorParams params_;
  GeographicLib::LocalCartesian local_cartesian_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  Eigen::Vector3d multipath_enu_m_ = Eigen::Vector3d::Zero();
  NlosEvent random_nlos_;
  bool random_nlos_active_ = false;
};

}  // namespace ins_ndt_fdie::sim
