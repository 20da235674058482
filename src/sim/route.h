/** @brief The vehicle's true motion along the route: pose, velocity, acceleration, body rates. */
#pragma once

#include "ground.h"
#include "route_path.h"
#include "scenario.h"
#include "speed_profile.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace ins_ndt_fdie::sim {

/** Truth of the body (IMU) frame FLU in the ENU `map` frame at time t. */
struct VehicleState {
  double t = 0.0;  ///< [s] from the scenario start
  Eigen::Vector3d position_enu_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< body FLU -> ENU
  Eigen::Vector3d velocity_enu_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_enu_mps2 = Eigen::Vector3d::Zero();    ///< kinematic, no gravity
  Eigen::Vector3d angular_rate_body_radps = Eigen::Vector3d::Zero();  ///< body FLU wrt ENU
  double s_m = 0.0;  ///< arc length driven (all laps)
  double speed_mps = 0.0;
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;  ///< R = Rz(yaw) Ry(pitch) Rx(roll)
};

/** A labelled time range of the drive (labels: segmentLabels()). */
struct Segment {
  double t_start_s = 0.0, t_end_s = 0.0;
  double s_start_m = 0.0, s_end_m = 0.0;
  std::string label;
};

/**
 * Position follows the path and the road height; velocity and acceleration are the exact
 * time derivatives of it (chain rule through s(t), the path tangent/curvature and the
 * separable terrain). Attitude: yaw = path heading; pitch and roll = road grade and bank,
 * suspension response to longitudinal/lateral acceleration, and a speed-scaled body
 * vibration. Body rates come from the analytic yaw rate and 5-point derivatives of roll and
 * pitch (error < 1e-9 rad/s), so integrating them reproduces the attitude.
 */
class Route {
 public:
  Route(const Scenario& scenario, const GroundModel& ground);

  VehicleState stateAt(double t) const;
  /** Position and attitude only (no derivatives): cheaper, for per-firing LiDAR poses. */
  Eigen::Isometry3d poseAt(double t) const;
  double duration() const { return duration_s_; }
  const RoutePath& path() const { return path_; }
  const SpeedProfile& speedProfile() const { return profile_; }
  /** Label time ranges; consecutive legs with the same label are merged. */
  std::vector<Segment> segments() const;
  /** Arc lengths of the stops (all laps). */
  const std::vector<double>& stops() const { return stops_s_m_; }

 private:
  void attitudeAngles(double t, double& roll, double& pitch, double& yaw) const;

  RoutePath path_;
  GroundModel ground_;  // a copy (small), so the route does not depend on the world
  VehicleParams vehicle_;
  SpeedProfile profile_;
  std::vector<std::string> leg_types_;
  std::vector<double> stops_s_m_;
  int laps_ = 1;
  double duration_s_ = 0.0;
};

/** Samples stateAt() every 1/rate_hz seconds over the whole drive (reference.csv). */
std::vector<VehicleState> sampleTrajectory(const Route& route, double rate_hz);

}  // namespace ins_ndt_fdie::sim
