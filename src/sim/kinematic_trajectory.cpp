/** @brief Analytic kinematics of the simulator trajectories. */
#include "kinematic_trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ins_ndt_fdie::sim {

NavState TrajectorySample::navState() const {
  NavState nav;
  nav.t = t;
  nav.position_enu_m = position_enu_m;
  nav.velocity_enu_mps = velocity_enu_mps;
  nav.attitude = q_enu_from_flu;
  return nav;
}

Eigen::Quaterniond quaternionFromYawPitchRollEnu(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .normalized();
}

StraightLineTrajectory::StraightLineTrajectory(Time t0, Time t1, const Eigen::Vector3d& start,
                                               double yaw, double pitch, double roll, double speed,
                                               double acceleration)
    : t0_(t0),
      t1_(t1),
      start_enu_m_(start),
      attitude_(quaternionFromYawPitchRollEnu(yaw, pitch, roll)),
      speed_mps_(speed),
      acceleration_mps2_(acceleration) {}

TrajectorySample StraightLineTrajectory::at(Time t) const {
  const double tau = t - t0_;
  const Eigen::Vector3d direction = attitude_ * Eigen::Vector3d::UnitX();
  TrajectorySample s;
  s.t = t;
  s.position_enu_m =
      start_enu_m_ + direction * (speed_mps_ * tau + 0.5 * acceleration_mps2_ * tau * tau);
  s.velocity_enu_mps = direction * (speed_mps_ + acceleration_mps2_ * tau);
  s.acceleration_enu_mps2 = direction * acceleration_mps2_;
  s.q_enu_from_flu = attitude_;
  return s;
}

ConstantRateTurnTrajectory::ConstantRateTurnTrajectory(Time t0, Time t1,
                                                       const Eigen::Vector3d& center, double radius,
                                                       double speed, double initial_angle,
                                                       bool turn_left)
    : t0_(t0),
      t1_(t1),
      center_enu_m_(center),
      radius_m_(radius),
      rate_radps_((turn_left ? 1.0 : -1.0) * speed / radius),
      initial_angle_rad_(initial_angle) {}

TrajectorySample ConstantRateTurnTrajectory::at(Time t) const {
  const double angle = initial_angle_rad_ + rate_radps_ * (t - t0_);
  const double c = std::cos(angle), s = std::sin(angle);
  TrajectorySample out;
  out.t = t;
  out.position_enu_m = center_enu_m_ + radius_m_ * Eigen::Vector3d(c, s, 0.0);
  out.velocity_enu_mps = radius_m_ * rate_radps_ * Eigen::Vector3d(-s, c, 0.0);
  out.acceleration_enu_mps2 = -radius_m_ * rate_radps_ * rate_radps_ * Eigen::Vector3d(c, s, 0.0);
  const double yaw = std::atan2(out.velocity_enu_mps.y(), out.velocity_enu_mps.x());
  out.q_enu_from_flu = quaternionFromYawPitchRollEnu(yaw, 0.0, 0.0);
  out.angular_rate_flu_radps = Eigen::Vector3d(0.0, 0.0, rate_radps_);
  return out;
}

SplineTrajectory::SplineTrajectory(Time t0, double knot_interval_s,
                                   std::vector<Eigen::Vector3d> control_enu_m)
    : t0_(t0), knot_interval_s_(knot_interval_s), control_enu_m_(std::move(control_enu_m)) {
  if (control_enu_m_.size() < 6 || !(knot_interval_s_ > 0.0)) {
    throw std::invalid_argument(
        "SplineTrajectory: needs >= 6 control points and a knot interval > 0");
  }
}

Time SplineTrajectory::endTime() const {
  return t0_ + knot_interval_s_ * static_cast<double>(control_enu_m_.size() - 5);
}

TrajectorySample SplineTrajectory::at(Time t) const {
  // Uniform quintic B-spline: position C4, so acceleration and body rates are C2 and the
  // sampled IMU has no kinks that a discrete integrator would turn into a systematic drift.
  static const double kBasis[6][6] = {{1, -5, 10, -10, 5, -1},  {26, -50, 20, 20, -20, 5},
                                      {66, 0, -60, 0, 30, -10}, {26, 50, 20, -20, -20, 10},
                                      {1, 5, 10, 10, 5, -5},    {0, 0, 0, 0, 0, 1}};
  const int segments = static_cast<int>(control_enu_m_.size()) - 5;
  const double x = std::clamp((t - t0_) / knot_interval_s_, 0.0, static_cast<double>(segments));
  const int segment = std::min(static_cast<int>(x), segments - 1);
  const double u = x - segment;
  double powers[6] = {1, u, u * u, u * u * u, u * u * u * u, u * u * u * u * u};
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = p, a = p, j = p;
  for (int i = 0; i < 6; ++i) {
    double b = 0, db = 0, ddb = 0, dddb = 0;
    for (int k = 0; k < 6; ++k) {
      const double c = kBasis[i][k] / 120.0;
      b += c * powers[k];
      if (k >= 1) db += c * k * powers[k - 1];
      if (k >= 2) ddb += c * k * (k - 1) * powers[k - 2];
      if (k >= 3) dddb += c * k * (k - 1) * (k - 2) * powers[k - 3];
    }
    const Eigen::Vector3d& c = control_enu_m_[segment + i];
    p += b * c;
    v += db * c;
    a += ddb * c;
    j += dddb * c;
  }
  const double h = knot_interval_s_;
  v /= h;
  a /= h * h;
  j /= h * h * h;
  TrajectorySample s;
  s.t = t;
  s.position_enu_m = p;
  s.velocity_enu_mps = v;
  s.acceleration_enu_mps2 = a;
  // Attitude along the velocity: yaw = atan2(vy, vx), FLU pitch = -atan2(vz, v_horizontal).
  const double vh2 = v.x() * v.x() + v.y() * v.y();
  const double vh = std::sqrt(vh2);
  const double yaw = std::atan2(v.y(), v.x());
  const double pitch = -std::atan2(v.z(), vh);
  const double yaw_rate = (v.x() * a.y() - v.y() * a.x()) / vh2;
  const double vh_rate = (v.x() * a.x() + v.y() * a.y()) / vh;
  const double pitch_rate = -(vh * a.z() - v.z() * vh_rate) / (vh2 + v.z() * v.z());
  s.q_enu_from_flu = quaternionFromYawPitchRollEnu(yaw, pitch, 0.0);
  // Z-Y-X Euler rates with roll 0 -> body rates.
  s.angular_rate_flu_radps =
      Eigen::Vector3d(-yaw_rate * std::sin(pitch), pitch_rate, yaw_rate * std::cos(pitch));
  return s;
}

SplineTrajectory SplineTrajectory::rectangleLoop(Time t0, double length_m, double width_m,
                                                 double speed_mps, int laps) {
  // Control points every 2 s of travel along the rectangle; the B-spline rounds the corners.
  const double step_m = 2.0 * speed_mps;
  const Eigen::Vector3d corners[4] = {
      {0, 0, 0}, {length_m, 0, 0}, {length_m, width_m, 0}, {0, width_m, 0}};
  std::vector<Eigen::Vector3d> points;
  for (int lap = 0; lap < laps; ++lap) {
    for (int side = 0; side < 4; ++side) {
      const Eigen::Vector3d& a = corners[side];
      const Eigen::Vector3d& b = corners[(side + 1) % 4];
      const int n = std::max(1, static_cast<int>(std::round((b - a).norm() / step_m)));
      for (int i = 0; i < n; ++i) points.push_back(a + (b - a) * (static_cast<double>(i) / n));
    }
  }
  // Five more points so the last lap closes smoothly.
  for (int i = 0; i < 5; ++i) points.push_back(points[i]);
  return SplineTrajectory(t0, 2.0, points);
}

}  // namespace ins_ndt_fdie::sim
