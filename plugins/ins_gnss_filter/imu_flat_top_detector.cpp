/** @brief ImuFlatTopDetector: lasting runs of bit-identical non-zero values per axis. */
#include "imu_flat_top_detector.h"

namespace ins_ndt_fdie::ins {

bool ImuFlatTopDetector::saturated(double t, const Eigen::Vector3d& specific_force,
                                   const Eigen::Vector3d& angular_rate, bool vehicle_stationary) {
  const std::array<double, 6> values = {specific_force.x(), specific_force.y(), specific_force.z(),
                                        angular_rate.x(),   angular_rate.y(),   angular_rate.z()};
  std::array<bool, 6> repeats{};
  int repeating_axes = 0;
  for (size_t axis = 0; axis < values.size(); ++axis) {
    repeats[axis] = have_previous_ && values[axis] == previous_[axis] && values[axis] != 0.0;
    if (!repeats[axis]) run_start_t_[axis] = t;
    repeating_axes += repeats[axis] || values[axis] == 0.0 ? 1 : 0;
    previous_[axis] = values[axis];
  }
  have_previous_ = true;
  // Every axis steady: a noise-free (simulated) signal or a driver resending one message, not
  // one axis at its full scale.
  if (min_duration_s_ <= 0.0 || repeating_axes == static_cast<int>(values.size())) return false;
  bool flat_top = false;
  for (size_t axis = 0; axis < values.size(); ++axis)
    flat_top = flat_top || (repeats[axis] && t - run_start_t_[axis] >= min_duration_s_);
  return flat_top && !vehicle_stationary;
}

}  // namespace ins_ndt_fdie::ins
