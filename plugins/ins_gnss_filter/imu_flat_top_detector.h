/** @brief Flat tops in IMU samples: the sign of a sensor clipping at its full scale. */
#pragma once

#include <Eigen/Core>

#include <array>

namespace ins_ndt_fdie::ins {

/**
 * A sensor driven beyond its range outputs its full-scale value, the same number sample after
 * sample; a sensor in range is never that steady for long on a moving vehicle (its noise and
 * the vibration change every sample). So bit-identical non-zero values on one of the six axes
 * for at least `min_duration_s` mark the samples of the run from then on as saturated. The
 * duration, not a sample count: a sensor sampled slower than its driver publishes repeats each
 * value a few times (comma2k19's phone gyro: runs of up to 7 samples, 67 ms, while driving).
 * A quantized sensor can repeat a value at standstill: the caller passes whether the vehicle
 * stands and nothing is flagged then (runs are still followed). Zero is never a flat top
 * (drivers write 0 for an axis they do not have), and neither is a sample whose every axis
 * repeats (or is 0): that is a noise-free simulated signal or a driver resending a message, not
 * one axis beyond its range.
 */
class ImuFlatTopDetector {
 public:
  /** min_duration_s <= 0: never flags. */
  explicit ImuFlatTopDetector(double min_duration_s) : min_duration_s_(min_duration_s) {}

  /** Adds one sample at time t [s] (any frame, the same for every call; t increasing); true
   *  when it is saturated. */
  bool saturated(double t, const Eigen::Vector3d& specific_force,
                 const Eigen::Vector3d& angular_rate, bool vehicle_stationary);

 private:
  double min_duration_s_;
  bool have_previous_ = false;
  std::array<double, 6> previous_{};
  std::array<double, 6> run_start_t_{};  ///< first sample of the current run of equal values
};

}  // namespace ins_ndt_fdie::ins
