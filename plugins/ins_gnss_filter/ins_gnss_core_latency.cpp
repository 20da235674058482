/** @brief INS/GNSS core: velocity-type measurements carried to their stamp (latency). */
#include "ins_gnss_core.h"

#include <cmath>

namespace ins_ndt_fdie::ins {

double InsGnssCore::gnssVelocityLatency_s() const {
  return params_.gnss_velocity_latency == "estimate" ? gnss_velocity_latency_.latency_s()
                                                     : params_.gnss_velocity_latency_s;
}

double InsGnssCore::vehicleSpeedLatency_s() const {
  return params_.vehicle_speed_latency == "estimate" ? vehicle_speed_latency_.latency_s()
                                                     : params_.vehicle_speed_latency_s;
}

Eigen::Vector3d InsGnssCore::gnssVelocityAtStamp(Time t, const Eigen::Vector3d& measured_ned) {
  if (params_.gnss_velocity_latency == "estimate") {
    // The horizontal axes only: a speed-and-course velocity has no vertical to learn from.
    const Eigen::MatrixXd horizontal = Eigen::Matrix<double, 2, 3>::Identity();
    gnss_velocity_latency_.add(t, measured_ned.head<2>(), horizontal, propagated_velocity_);
  }
  // A velocity stamped t that is `latency` late describes t - latency: the IMU's velocity
  // change since then carries it to t (not the filter's past state, which predates the
  // corrections made since).
  const double latency = gnssVelocityLatency_s();
  if (latency <= 0.0) return measured_ned;
  const std::optional<Eigen::Vector3d> change = propagated_velocity_.change(t - latency, t);
  return change ? Eigen::Vector3d(measured_ned + *change) : measured_ned;
}

double InsGnssCore::vehicleSpeedAtStamp(Time t, double measured_mps, const InsState& at) {
  if (params_.vehicle_speed_latency == "fixed") {
    return measured_mps + params_.vehicle_speed_latency_s * forwardAcceleration_mps2(at);
  }
  // The speed measures the velocity along the direction of travel (horizontal: the speed of
  // a car on a grade differs from it by the cosine, < 0.5 % at 10 %).
  Eigen::Vector3d direction(at.velocity_ned_mps.x(), at.velocity_ned_mps.y(), 0.0);
  constexpr double kMinDirectionSpeed_mps = 1.0;  // below, the direction is noise
  if (direction.norm() < kMinDirectionSpeed_mps) return measured_mps;
  direction.normalize();
  vehicle_speed_latency_.add(t, Eigen::VectorXd::Constant(1, measured_mps), direction.transpose(),
                             propagated_velocity_);
  const double latency = vehicle_speed_latency_.latency_s();
  if (latency <= 0.0) return measured_mps;
  const std::optional<Eigen::Vector3d> change = propagated_velocity_.change(t - latency, t);
  return change ? measured_mps + direction.dot(*change) : measured_mps;
}

}  // namespace ins_ndt_fdie::ins
