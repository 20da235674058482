/** @brief VLP-16 model: MRPT calibration beam table, firing timing, motion-distorted sweeps. */
#pragma once

#include "ray_caster.h"
#include "route.h"
#include "scenario.h"

#include <ins_ndt_fdie/types.h>

#include <array>
#include <string>
#include <vector>

namespace ins_ndt_fdie::sim {

/** Vertical angles [deg] by laser id, from MRPT's velodyne_default_calib_VLP-16.xml. */
const std::array<double, 16>& vlp16ElevationsDeg();
/** Ring of each laser id: rank of its elevation, 0 = lowest (as the Velodyne driver). */
const std::array<uint16_t, 16>& vlp16RingOfLaser();
/** The first 16 <vertCorrection_> values of an MRPT Velodyne calibration XML file. */
std::vector<double> readMrptCalibrationElevationsDeg(const std::string& path);

/**
 * Whether an echo is strong enough to be detected: its power falls as reflectivity x
 * cos(incidence) / range^2, and a 10 %-reflectivity target hit head-on is detected up to
 * `range_at_10pct_m` (<= 0: every echo is detected).
 */
bool echoDetectable(double range_m, double reflectivity, double cos_incidence,
                    double range_at_10pct_m);

/** Random draws for one return (range and intensity Gaussians, a dropout uniform). */
struct ReturnNoise {
  double range_normal = 0.0, intensity_normal = 0.0, uniform = 1.0;
};

/** A sweep: the driver's view (each point in the sensor frame at its firing time) and truth. */
struct SimulatedSweep {
  LidarScan scan;         ///< motion-distorted, per-point time from the sweep start
  LidarScan undistorted;  ///< same returns in the sensor frame at the sweep start
  /** Per point: static primitive id, Hit::kGround, or RayCaster::kDynamicIdOffset + index of
   *  World::moving_objects (truth labels for dynamic-object tests). */
  std::vector<int32_t> hit_ids;
  size_t rays_cast = 0;
};

/**
 * 16 lasers fire in id order 2.304 us apart at each azimuth step (as the VLP-16's firing
 * sequence); the head turns clockwise seen from above at rate_hz. Each firing uses the
 * vehicle pose at its own time (interpolated between per-column route poses), so a sweep
 * taken while moving is distorted exactly as a real one. Randomness (range noise, dropouts,
 * intensity noise) comes from a generator seeded by (scenario seed, sweep index), so any
 * sweep can be regenerated alone and two runs are identical.
 */
class Vlp16Simulator {
 public:
  static constexpr double kLaserInterval_s = 2.304e-6;

  Vlp16Simulator(const LidarParams& params, uint64_t seed);

  size_t columnsPerSweep() const { return columns_; }
  double sweepPeriod() const { return 1.0 / params_.rate_hz; }
  /** Sweeps that fit entirely in [0, duration_s]. */
  size_t sweepCount(double duration_s) const;
  /** Sensor pose in the body frame (lever arm, boresight roll-pitch-yaw). */
  const Eigen::Isometry3d& bodyToLidar() const { return body_to_lidar_; }
  const LidarParams& params() const { return params_; }

  /** Sweep number `index`, starting at index / rate_hz. */
  SimulatedSweep sweep(size_t index, const Route& route, const RayCaster& caster) const;

 private:
  void emitReturn(const Ray& ray, const Eigen::Vector3d& dir_sensor, const Hit& hit,
                  const ReturnNoise& noise, size_t laser, double time_offset_s,
                  const Eigen::Isometry3d& start_inverse, SimulatedSweep& out) const;

  LidarParams params_;
  uint64_t seed_;
  size_t columns_;
  Eigen::Isometry3d body_to_lidar_;
  std::array<double, 16> cos_elev_, sin_elev_;
};

}  // namespace ins_ndt_fdie::sim
