/** @brief Natural cubic splines and the reference-epoch trajectory built from them. */
#include "reference_trajectory.h"

#include <ins_ndt_fdie/attitude.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ins_ndt_fdie::sim {

NaturalCubicSpline::NaturalCubicSpline(std::vector<double> knots, std::vector<double> values)
    : knots_(std::move(knots)), values_(std::move(values)) {
  const size_t n = knots_.size();
  if (n < 2 || values_.size() != n)
    throw std::invalid_argument("NaturalCubicSpline: needs >= 2 knots and one value per knot");
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(knots_[i]) || !std::isfinite(values_[i]))
      throw std::invalid_argument("NaturalCubicSpline: non-finite knot or value at " +
                                  std::to_string(i));
    if (i > 0 && !(knots_[i] > knots_[i - 1]))
      throw std::invalid_argument("NaturalCubicSpline: knots not strictly increasing at " +
                                  std::to_string(i));
  }
  // Continuity of the first derivative at the inner knots (M = second derivatives, M_0 = M_n =
  // 0): h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (slope_i - slope_{i-1}),
  // tridiagonal and diagonally dominant, solved by forward elimination and back substitution.
  second_derivatives_.assign(n, 0.0);
  if (n < 3) return;
  std::vector<double> diagonal(n, 0.0), rhs(n, 0.0);
  const auto h = [this](size_t i) { return knots_[i + 1] - knots_[i]; };
  const auto slope = [this, &h](size_t i) { return (values_[i + 1] - values_[i]) / h(i); };
  for (size_t i = 1; i + 1 < n; ++i) {
    diagonal[i] = 2.0 * (h(i - 1) + h(i));
    rhs[i] = 6.0 * (slope(i) - slope(i - 1));
  }
  for (size_t i = 2; i + 1 < n; ++i) {
    const double factor = h(i - 1) / diagonal[i - 1];
    diagonal[i] -= factor * h(i - 1);
    rhs[i] -= factor * rhs[i - 1];
  }
  for (size_t i = n - 2; i >= 1; --i)
    second_derivatives_[i] = (rhs[i] - h(i) * second_derivatives_[i + 1]) / diagonal[i];
}

NaturalCubicSpline::Evaluation NaturalCubicSpline::evaluate(double t) const {
  Evaluation e;
  if (t < knots_.front() || t > knots_.back()) {
    e.value = t < knots_.front() ? values_.front() : values_.back();
    return e;
  }
  // The end knots belong to their segments: the derivatives there are the spline's own.
  const size_t last_segment = knots_.size() - 2;
  const size_t i = std::min(
      last_segment,
      static_cast<size_t>(std::upper_bound(knots_.begin(), knots_.end(), t) - knots_.begin()) - 1);
  const double h = knots_[i + 1] - knots_[i];
  const double a = knots_[i + 1] - t, b = t - knots_[i];
  const double m0 = second_derivatives_[i], m1 = second_derivatives_[i + 1];
  const double c0 = values_[i] / h - m0 * h / 6.0, c1 = values_[i + 1] / h - m1 * h / 6.0;
  e.value = (m0 * a * a * a + m1 * b * b * b) / (6.0 * h) + c0 * a + c1 * b;
  e.first = (m1 * b * b - m0 * a * a) / (2.0 * h) - c0 + c1;
  e.second = (m0 * a + m1 * b) / h;
  return e;
}

namespace {

/** Z-Y-X Euler angles (yaw, pitch, roll) of q = Rz(yaw) Ry(pitch) Rx(roll). */
Eigen::Vector3d yawPitchRoll(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return {std::atan2(r(1, 0), r(0, 0)), -std::asin(std::clamp(r(2, 0), -1.0, 1.0)),
          std::atan2(r(2, 1), r(2, 2))};
}

double unwrapNear(double angle_rad, double previous_rad) {
  return previous_rad + std::remainder(angle_rad - previous_rad, 2.0 * M_PI);
}

}  // namespace

ReferenceTrajectory::ReferenceTrajectory(const Trajectory& reference, const Datum& datum) {
  std::vector<double> times;
  std::vector<double> columns[6];  // east, north, up, yaw, pitch, roll
  for (size_t k = 0; k < reference.size(); ++k) {
    const TrajectoryRecord& r = reference[k];
    if (!std::isfinite(r.roll_deg) || !std::isfinite(r.pitch_deg) ||
        !std::isfinite(r.heading_deg) || !std::isfinite(r.position.height_m))
      throw std::invalid_argument("ReferenceTrajectory: epoch " + std::to_string(k) +
                                  " has no finite position and attitude");
    const Eigen::Vector3d enu = datum.toEnu(r.position);
    Eigen::Vector3d ypr =
        yawPitchRoll(enuFluFromEulerNed({r.roll_deg, r.pitch_deg, r.heading_deg}));
    if (k > 0)
      for (int axis = 0; axis < 3; ++axis)
        ypr[axis] = unwrapNear(ypr[axis], columns[3 + axis][k - 1]);
    times.push_back(r.time_s);
    for (int axis = 0; axis < 3; ++axis) {
      columns[axis].push_back(enu[axis]);
      columns[3 + axis].push_back(ypr[axis]);
    }
  }
  try {
    for (int c = 0; c < 3; ++c) position_.emplace_back(times, columns[c]);
    for (int c = 3; c < 6; ++c) euler_.emplace_back(times, columns[c]);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("ReferenceTrajectory: ") + e.what());
  }
}

TrajectorySample ReferenceTrajectory::at(Time t) const {
  TrajectorySample s;
  s.t = t;
  for (int axis = 0; axis < 3; ++axis) {
    const NaturalCubicSpline::Evaluation e = position_[axis].evaluate(t);
    s.position_enu_m[axis] = e.value;
    s.velocity_enu_mps[axis] = e.first;
    s.acceleration_enu_mps2[axis] = e.second;
  }
  const NaturalCubicSpline::Evaluation yaw = euler_[0].evaluate(t);
  const NaturalCubicSpline::Evaluation pitch = euler_[1].evaluate(t);
  const NaturalCubicSpline::Evaluation roll = euler_[2].evaluate(t);
  s.q_enu_from_flu = quaternionFromYawPitchRollEnu(yaw.value, pitch.value, roll.value);
  // Body rates of R = Rz(yaw) Ry(pitch) Rx(roll) from the Euler-angle rates.
  const double sr = std::sin(roll.value), cr = std::cos(roll.value);
  const double sp = std::sin(pitch.value), cp = std::cos(pitch.value);
  s.angular_rate_flu_radps =
      Eigen::Vector3d(roll.first - yaw.first * sp, pitch.first * cr + yaw.first * sr * cp,
                      -pitch.first * sr + yaw.first * cr * cp);
  return s;
}

}  // namespace ins_ndt_fdie::sim
