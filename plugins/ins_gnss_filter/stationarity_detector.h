/** @brief Stationarity from vehicle speed if present, else from IMU variance. */
#pragma once

#include "strapdown.h"

#include <deque>

namespace ins_ndt_fdie::ins {

struct StationarityParams {
  double window_s = 0.5;
  double max_accel_std_mps2 = 0.05;  ///< per-axis std (norm over axes) of specific force
  double max_gyro_std_radps = 0.005;
  /** |mean rate - gyro bias estimate|: a smooth turn is not a stop (large enough for an
   *  uncalibrated consumer gyro before its bias is estimated: ~0.07 rad/s seen on phones). */
  double max_gyro_mean_radps = 0.1;
  double max_speed_mps = 0.05;   ///< vehicle speed below this is a stop
  double speed_timeout_s = 0.5;  ///< vehicle speed older than this: fall back to the IMU
  /** Without vehicle speed, a GNSS (Doppler) speed above this vetoes the IMU detector: a
   *  smooth, vibration-free start or creep looks like a stop to accelerometer variance. */
  double max_gnss_speed_mps = 0.5;
  double gnss_speed_timeout_s = 1.5;  ///< GNSS speed older than this: no veto (1 Hz receivers)
  /** Without vehicle speed, once aligned: the window's mean specific force, bias-compensated
   *  and levelled with the filter attitude, must have no horizontal part above this plus 3
   *  sigma of the accelerometer bias and tilt estimates (a stop has no acceleration; a smooth
   *  braking or start, which variance alone misses, has). */
  double max_horizontal_accel_mps2 = 0.15;
};

class StationarityDetector {
 public:
  explicit StationarityDetector(const StationarityParams& params) : params_(params) {}

  void addImu(const ImuRatesFrd& raw);
  void addVehicleSpeed(Time t, double speed_mps);
  /** Horizontal GNSS speed (only a veto of the IMU detector, see max_gnss_speed_mps). */
  void addGnssSpeed(Time t, double speed_mps);
  void reset();

  /** Speed-based when a recent vehicle speed is known, else the IMU detector unless a recent
   *  GNSS speed says the vehicle moves. */
  bool isStationary(Time t, const Eigen::Vector3d& gyro_bias_frd_radps) const;
  bool usesVehicleSpeed(Time t) const;
  bool imuDetectorStationary(const Eigen::Vector3d& gyro_bias_frd_radps) const;
  /** The window covers at least window_s. */
  bool windowFull() const;
  Eigen::Vector3d meanSpecificForceFrd() const;
  Eigen::Vector3d meanAngularRateFrd() const;

 private:
  void recomputeSums();

  StationarityParams params_;
  std::deque<ImuRatesFrd> window_;
  Eigen::Matrix<double, 6, 1> sum_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> sum_squares_ = Eigen::Matrix<double, 6, 1>::Zero();
  int pops_since_recompute_ = 0;
  Time last_speed_t_ = -1e300;
  double last_speed_mps_ = 0.0;
  Time last_gnss_speed_t_ = -1e300;
  double last_gnss_speed_mps_ = 0.0;
};

}  // namespace ins_ndt_fdie::ins
