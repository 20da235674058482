/** @brief Smooth trajectories (line, turn, quintic B-spline) with analytic derivatives. */
#pragma once

#include <ins_ndt_fdie/types.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace ins_ndt_fdie::sim {

/** Truth at one instant, in the local ENU `map` frame (Earth-fixed), body FLU. */
struct TrajectorySample {
  Time t = 0.0;
  Eigen::Vector3d position_enu_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_enu_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_enu_mps2 = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_enu_from_flu = Eigen::Quaterniond::Identity();
  /** Angular rate of the body w.r.t. the map (= Earth) frame, in body FLU axes. */
  Eigen::Vector3d angular_rate_flu_radps = Eigen::Vector3d::Zero();

  NavState navState() const;
};

class KinematicTrajectory {
 public:
  virtual ~KinematicTrajectory() = default;
  virtual TrajectorySample at(Time t) const = 0;
  virtual Time startTime() const = 0;
  virtual Time endTime() const = 0;
};

/** Body attitude in the map frame: q = Rz(yaw) Ry(pitch) Rx(roll), ENU / FLU (yaw from east). */
Eigen::Quaterniond quaternionFromYawPitchRollEnu(double yaw_rad, double pitch_rad, double roll_rad);

/**
 * Motion along the body x axis with constant acceleration (speed 0: a static IMU with any
 * attitude, for leveling tests).
 */
class StraightLineTrajectory : public KinematicTrajectory {
 public:
  StraightLineTrajectory(Time t0, Time t1, const Eigen::Vector3d& start_enu_m, double yaw_rad,
                         double pitch_rad, double roll_rad, double speed_mps,
                         double acceleration_mps2);
  TrajectorySample at(Time t) const override;
  Time startTime() const override { return t0_; }
  Time endTime() const override { return t1_; }

 private:
  Time t0_, t1_;
  Eigen::Vector3d start_enu_m_;
  Eigen::Quaterniond attitude_;
  double speed_mps_, acceleration_mps2_;
};

/** A level circle at constant speed; positive yaw rate turns left (counter-clockwise). */
class ConstantRateTurnTrajectory : public KinematicTrajectory {
 public:
  ConstantRateTurnTrajectory(Time t0, Time t1, const Eigen::Vector3d& center_enu_m, double radius_m,
                             double speed_mps, double initial_angle_rad, bool turn_left);
  TrajectorySample at(Time t) const override;
  Time startTime() const override { return t0_; }
  Time endTime() const override { return t1_; }

 private:
  Time t0_, t1_;
  Eigen::Vector3d center_enu_m_;
  double radius_m_, rate_radps_, initial_angle_rad_;
};

/**
 * Uniform quintic B-spline of position (C4: specific force and body rates are C2); the attitude
 * follows the velocity (yaw and pitch from its direction, roll zero), as a car without
 * side-slip, so NHC holds exactly. The speed must stay above ~0.5 m/s (heading is undefined
 * at rest); use StraightLineTrajectory with speed 0 for stops. Times outside
 * [startTime(), endTime()] are clamped to the ends (check endTime() covers the scenario).
 */
class SplineTrajectory : public KinematicTrajectory {
 public:
  SplineTrajectory(Time t0, double knot_interval_s, std::vector<Eigen::Vector3d> control_enu_m);
  TrajectorySample at(Time t) const override;
  Time startTime() const override { return t0_; }
  Time endTime() const override;

  /** A closed rounded-rectangle drive of `laps` laps at about speed_mps (controls every 2 s). */
  static SplineTrajectory rectangleLoop(Time t0, double length_m, double width_m, double speed_mps,
                                        int laps);

 private:
  Time t0_;
  double knot_interval_s_;
  std::vector<Eigen::Vector3d> control_enu_m_;
};

}  // namespace ins_ndt_fdie::sim
