/** @brief Vehicle truth along the route: speed planning constraints, pose and derivatives. */
#include "route.h"

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kRateStep_s = 1e-3;  // 5-point stencil step for roll/pitch rates

std::vector<SpeedConstraint> planConstraints(const RoutePath& path, const RouteParams& route,
                                             std::vector<double>& stops) {
  std::vector<SpeedConstraint> constraints;
  const double lap_m = path.length();
  for (int lap = 0; lap < route.laps; ++lap) {
    const double offset = lap * lap_m;
    for (size_t i = 0; i < path.legCount(); ++i)
      constraints.push_back({offset + path.vertexS(i), offset + path.vertexS(i + 1),
                             route.legs[i].max_speed_mps, -1.0});
    for (const auto& turn : path.turns())
      constraints.push_back({offset + turn.s_start_m, offset + turn.s_end_m,
                             std::sqrt(route.max_lateral_accel_mps2 / turn.max_abs_curvature_1pm),
                             -1.0});
    for (size_t i = 0; i < path.legCount(); ++i) {
      const bool last = i + 1 == path.legCount();
      if (route.legs[i].type != "intersection_dynamic" || (last && !route.closed)) continue;
      double s_stop = path.vertexS(i + 1) - route.stop_before_intersection_m;
      for (const auto& turn : path.turns())  // stop before a turn begins, not inside it
        if (s_stop > turn.s_start_m - 1.0 && s_stop < turn.s_end_m) s_stop = turn.s_start_m - 1.0;
      if (s_stop <= path.vertexS(i) + 1.0) continue;
      stops.push_back(offset + s_stop);
      constraints.push_back({offset + s_stop, offset + s_stop, 0.0, route.stop_duration_s});
    }
  }
  return constraints;
}

/** d/dt of a scalar function with the 5-point stencil (error O(h^4)). */
template <class F>
double derivative5(const F& f, double t, double h) {
  return (f(t - 2 * h) - 8 * f(t - h) + 8 * f(t + h) - f(t + 2 * h)) / (12 * h);
}

}  // namespace

Route::Route(const Scenario& scenario, const GroundModel& ground)
    : path_(scenario.route, scenario.source),
      ground_(ground),
      vehicle_(scenario.vehicle),
      laps_(scenario.route.closed ? scenario.route.laps : 1) {
  for (const auto& leg : scenario.route.legs) leg_types_.push_back(leg.type);
  const auto constraints = planConstraints(path_, scenario.route, stops_s_m_);
  profile_ = SpeedProfile(laps_ * path_.length(), constraints,
                          scenario.route.max_longitudinal_accel_mps2, scenario.route.max_jerk_mps3,
                          scenario.route.initial_static_s, scenario.route.final_static_s);
  duration_s_ = profile_.duration();
  if (scenario.header.duration_s > 0.0)
    duration_s_ = std::min(duration_s_, scenario.header.duration_s);
}

void Route::attitudeAngles(double t, double& roll, double& pitch, double& yaw) const {
  const Motion m = profile_.at(t);
  const PathPoint p = path_.at(m.s_m);
  const Eigen::Vector2d tangent(std::cos(p.heading_rad), std::sin(p.heading_rad));
  const Eigen::Vector2d left(-tangent.y(), tangent.x());
  const Eigen::Vector2d grad = ground_.roadGradient(p.xy_m.x(), p.xy_m.y());
  const double lateral_accel = m.speed_mps * m.speed_mps * p.curvature_1pm;
  // Vibration grows with speed and vanishes at standstill, as on a real car (ZUPT holds).
  const double vib = vehicle_.vibration_amplitude_deg * kDeg * m.speed_mps / 15.0;
  const double w = 2.0 * M_PI * vehicle_.vibration_frequency_hz;
  // Roll: bank (ground rising to the left lifts the left side) plus outward lean in turns.
  roll = std::atan(grad.dot(left)) + vehicle_.roll_per_lateral_accel_deg * kDeg * lateral_accel +
         vib * std::sin(w * t);
  // Pitch (FLU, positive = nose down): uphill lifts the nose; braking dips it.
  pitch = -std::atan(grad.dot(tangent)) -
          vehicle_.pitch_per_longitudinal_accel_deg * kDeg * m.accel_mps2 +
          0.7 * vib * std::sin(1.31 * w * t + 1.0);
  yaw = p.heading_rad;
}

Eigen::Isometry3d Route::poseAt(double t) const {
  double roll = 0, pitch = 0, yaw = 0;
  attitudeAngles(t, roll, pitch, yaw);
  const PathPoint p = path_.at(profile_.at(t).s_m);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = Eigen::Vector3d(
      p.xy_m.x(), p.xy_m.y(),
      ground_.roadHeight(p.xy_m.x(), p.xy_m.y()) + vehicle_.body_height_above_road_m);
  return pose;
}

VehicleState Route::stateAt(double t) const {
  VehicleState st;
  st.t = t;
  const Motion m = profile_.at(t);
  const PathPoint p = path_.at(m.s_m);
  const Eigen::Vector2d tangent(std::cos(p.heading_rad), std::sin(p.heading_rad));
  const Eigen::Vector2d left(-tangent.y(), tangent.x());
  const Eigen::Vector2d v_xy = m.speed_mps * tangent;
  const Eigen::Vector2d a_xy =
      m.accel_mps2 * tangent + m.speed_mps * m.speed_mps * p.curvature_1pm * left;
  const Eigen::Vector2d grad = ground_.roadGradient(p.xy_m.x(), p.xy_m.y());
  const Eigen::Vector2d curv = ground_.roadCurvature(p.xy_m.x(), p.xy_m.y());
  st.s_m = m.s_m;
  st.speed_mps = m.speed_mps;
  st.position_enu_m << p.xy_m,
      ground_.roadHeight(p.xy_m.x(), p.xy_m.y()) + vehicle_.body_height_above_road_m;
  st.velocity_enu_mps << v_xy, grad.dot(v_xy);
  st.acceleration_enu_mps2 << a_xy,
      grad.dot(a_xy) + curv.x() * v_xy.x() * v_xy.x() + curv.y() * v_xy.y() * v_xy.y();
  attitudeAngles(t, st.roll_rad, st.pitch_rad, st.yaw_rad);
  const auto roll_of = [this](double tt) {
    double r, p, y;
    attitudeAngles(tt, r, p, y);
    return r;
  };
  const auto pitch_of = [this](double tt) {
    double r, p, y;
    attitudeAngles(tt, r, p, y);
    return p;
  };
  const double roll_rate = derivative5(roll_of, t, kRateStep_s);
  const double pitch_rate = derivative5(pitch_of, t, kRateStep_s);
  const double yaw_rate = p.curvature_1pm * m.speed_mps;
  const double sr = std::sin(st.roll_rad), cr = std::cos(st.roll_rad);
  const double sp = std::sin(st.pitch_rad), cp = std::cos(st.pitch_rad);
  // Body rates of R = Rz(yaw) Ry(pitch) Rx(roll) from the Euler angle rates.
  st.angular_rate_body_radps << roll_rate - yaw_rate * sp, pitch_rate * cr + yaw_rate * cp * sr,
      -pitch_rate * sr + yaw_rate * cp * cr;
  st.attitude = Eigen::AngleAxisd(st.yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(st.pitch_rad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(st.roll_rad, Eigen::Vector3d::UnitX());
  return st;
}

std::vector<Segment> Route::segments() const {
  std::vector<Segment> out;
  const double lap_m = path_.length();
  for (int lap = 0; lap < laps_; ++lap) {
    for (size_t i = 0; i < path_.legCount(); ++i) {
      Segment seg;
      seg.s_start_m = lap * lap_m + path_.vertexS(i);
      seg.s_end_m = lap * lap_m + path_.vertexS(i + 1);
      seg.label = leg_types_[i];
      seg.t_start_s = out.empty() ? 0.0 : profile_.timeAtS(seg.s_start_m);
      seg.t_end_s = profile_.timeAtS(seg.s_end_m);
      if (seg.t_start_s >= duration_s_) break;
      if (!out.empty() && out.back().label == seg.label) {
        out.back().t_end_s = seg.t_end_s;
        out.back().s_end_m = seg.s_end_m;
      } else {
        out.push_back(seg);
      }
    }
  }
  if (!out.empty()) out.back().t_end_s = duration_s_;  // the final stop belongs to the last leg
  for (auto& seg : out) seg.t_end_s = std::min(seg.t_end_s, duration_s_);
  return out;
}

std::vector<VehicleState> sampleTrajectory(const Route& route, double rate_hz) {
  std::vector<VehicleState> states;
  const size_t n = static_cast<size_t>(std::floor(route.duration() * rate_hz + 1e-9)) + 1;
  states.reserve(n);
  for (size_t k = 0; k < n; ++k) states.push_back(route.stateAt(k / rate_hz));
  return states;
}

}  // namespace ins_ndt_fdie::sim
