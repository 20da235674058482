/** @brief Strapdown mechanization: velocity, position and attitude updates at IMU rate. */
#include "strapdown.h"

#include <ins_ndt_fdie/earth_model.h>

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie::ins {
namespace {

/** Body-frame increments over one step under the linear-rate model. */
struct BodyIncrements {
  Eigen::Vector3d rotation_rad;  ///< incl. coning
  Eigen::Vector3d velocity_mps;  ///< in the body frame at the step start, incl. sculling
};

BodyIncrements bodyIncrements(const ImuStep& step) {
  const double dt = step.dt();
  const Eigen::Vector3d& w0 = step.start.angular_rate_frd_radps;
  const Eigen::Vector3d& w1 = step.end.angular_rate_frd_radps;
  const Eigen::Vector3d& f0 = step.start.specific_force_frd_mps2;
  const Eigen::Vector3d& f1 = step.end.specific_force_frd_mps2;
  const Eigen::Vector3d dtheta = step.mean_angular_rate_frd_radps * dt;
  const Eigen::Vector3d dv = step.mean_specific_force_frd_mps2 * dt;
  const double dt2_over_12 = dt * dt / 12.0;
  BodyIncrements inc;
  inc.rotation_rad = dtheta + dt2_over_12 * w0.cross(w1);
  inc.velocity_mps = dv + 0.5 * dtheta.cross(dv) + dt2_over_12 * (w0.cross(f1) + f0.cross(w1));
  return inc;
}

/** Integral over [a, b] of the Lagrange basis polynomial i through nodes tau[0..2]. */
double lagrangeIntegral(const double tau[3], int i, double a, double b) {
  const int j = (i + 1) % 3, m = (i + 2) % 3;
  const double p = tau[j], q = tau[m];
  const auto antiderivative = [p, q](double x) {
    return x * x * x / 3.0 - 0.5 * (p + q) * x * x + p * q * x;
  };
  return (antiderivative(b) - antiderivative(a)) / ((tau[i] - p) * (tau[i] - q));
}

double lagrangeValue(const double tau[3], int i, double x) {
  const int j = (i + 1) % 3, m = (i + 2) % 3;
  return (x - tau[j]) * (x - tau[m]) / ((tau[i] - tau[j]) * (tau[i] - tau[m]));
}

/** Earth-related rates and gravity at one point. */
struct LocalFrameRates {
  Eigen::Vector3d earth_rate_ned;      ///< w_ie^n
  Eigen::Vector3d transport_rate_ned;  ///< w_en^n
  Eigen::Vector3d gravity_ned;
  EarthRadii radii;
};

LocalFrameRates localFrameRates(double lat_rad, double height_m, const Eigen::Vector3d& v_ned) {
  LocalFrameRates r;
  r.radii = earthRadii(lat_rad);
  r.earth_rate_ned = earthRateNed_radps(lat_rad);
  r.transport_rate_ned = transportRateNed_radps(lat_rad, height_m, v_ned, r.radii);
  r.gravity_ned = Eigen::Vector3d(0.0, 0.0, normalGravity_mps2(lat_rad, height_m));
  return r;
}

/** Velocity change over dt given the body increment and the mid-point frame rates. */
Eigen::Vector3d velocityChange(const BodyIncrements& inc, const Eigen::Matrix3d& c_nb_start,
                               const LocalFrameRates& mid, const Eigen::Vector3d& v_mid,
                               double dt) {
  // The NED frame rotates by (w_ie + w_en) dt during the step: express the body increment
  // in the mid-step NED axes.
  const Eigen::Vector3d nav_rotation = (mid.earth_rate_ned + mid.transport_rate_ned) * dt;
  const Eigen::Vector3d dv_specific_force =
      (Eigen::Matrix3d::Identity() - 0.5 * skew(nav_rotation)) * c_nb_start * inc.velocity_mps;
  const Eigen::Vector3d coriolis = (2.0 * mid.earth_rate_ned + mid.transport_rate_ned).cross(v_mid);
  return dv_specific_force + (mid.gravity_ned - coriolis) * dt;
}

}  // namespace

ImuRatesFrd compensateImu(const ImuRatesFrd& raw, const ImuErrors& e) {
  ImuRatesFrd out;
  out.t = raw.t;
  out.specific_force_frd_mps2 = (raw.specific_force_frd_mps2 - e.accel_bias_frd_mps2)
                                    .cwiseQuotient(Eigen::Vector3d::Ones() + e.accel_scale);
  out.angular_rate_frd_radps = (raw.angular_rate_frd_radps - e.gyro_bias_frd_radps)
                                   .cwiseQuotient(Eigen::Vector3d::Ones() + e.gyro_scale);
  return out;
}

ImuRatesFrd interpolateRates(const ImuRatesFrd& a, const ImuRatesFrd& b, Time t) {
  const double span = b.t - a.t;
  double w = span > 0.0 ? (t - a.t) / span : 1.0;
  w = std::min(1.0, std::max(0.0, w));
  ImuRatesFrd out;
  out.t = t;
  out.specific_force_frd_mps2 =
      (1.0 - w) * a.specific_force_frd_mps2 + w * b.specific_force_frd_mps2;
  out.angular_rate_frd_radps = (1.0 - w) * a.angular_rate_frd_radps + w * b.angular_rate_frd_radps;
  return out;
}

ImuStep linearImuStep(const ImuRatesFrd& start, const ImuRatesFrd& end) {
  ImuStep step;
  step.start = start;
  step.end = end;
  step.mean_specific_force_frd_mps2 =
      0.5 * (start.specific_force_frd_mps2 + end.specific_force_frd_mps2);
  step.mean_angular_rate_frd_radps =
      0.5 * (start.angular_rate_frd_radps + end.angular_rate_frd_radps);
  return step;
}

ImuStep compensateImuStep(const ImuStep& raw, const ImuErrors& errors) {
  ImuStep out;
  out.start = compensateImu(raw.start, errors);
  out.end = compensateImu(raw.end, errors);
  ImuRatesFrd mean;
  mean.specific_force_frd_mps2 = raw.mean_specific_force_frd_mps2;
  mean.angular_rate_frd_radps = raw.mean_angular_rate_frd_radps;
  mean = compensateImu(mean, errors);
  out.mean_specific_force_frd_mps2 = mean.specific_force_frd_mps2;
  out.mean_angular_rate_frd_radps = mean.angular_rate_frd_radps;
  return out;
}

void ImuSampleInterpolator::push(const ImuRatesFrd& sample) {
  samples_[0] = samples_[1];
  samples_[1] = samples_[2];
  samples_[2] = sample;
  count_ = std::min(count_ + 1, 3);
}

bool ImuSampleInterpolator::quadraticUsable(Time a) const {
  if (!quadratic || count_ < 3) return false;
  const double h1 = samples_[1].t - samples_[0].t;
  const double h2 = samples_[2].t - samples_[1].t;
  return h1 > 0.0 && h2 > 0.0 && h1 <= max_quadratic_interval_s && h2 <= max_quadratic_interval_s &&
         h1 <= 2.0 * h2 && h2 <= 2.0 * h1 && a >= samples_[1].t - 1e-9;
}

ImuRatesFrd ImuSampleInterpolator::ratesAt(Time t) const {
  if (count_ < 2) return samples_[2];
  const Time clamped = std::min(samples_[2].t, std::max(samples_[1].t, t));
  if (!quadraticUsable(clamped)) return interpolateRates(samples_[1], samples_[2], clamped);
  // Node times relative to the latest sample: absolute stamps (~1e9 s) would lose precision.
  const double tau[3] = {samples_[0].t - samples_[2].t, samples_[1].t - samples_[2].t, 0.0};
  const double x = clamped - samples_[2].t;
  ImuRatesFrd out;
  out.t = t;
  for (int i = 0; i < 3; ++i) {
    const double w = lagrangeValue(tau, i, x);
    out.specific_force_frd_mps2 += w * samples_[i].specific_force_frd_mps2;
    out.angular_rate_frd_radps += w * samples_[i].angular_rate_frd_radps;
  }
  return out;
}

ImuStep ImuSampleInterpolator::step(Time a, Time b) const {
  ImuRatesFrd start = ratesAt(a), end = ratesAt(b);
  start.t = a;
  end.t = b;
  if (!quadraticUsable(a) || !(b > a)) return linearImuStep(start, end);
  ImuStep step;
  step.start = start;
  step.end = end;
  const double tau[3] = {samples_[0].t - samples_[2].t, samples_[1].t - samples_[2].t, 0.0};
  const double xa = a - samples_[2].t, xb = std::min(b, samples_[2].t) - samples_[2].t;
  for (int i = 0; i < 3; ++i) {
    const double w = lagrangeIntegral(tau, i, xa, xb) / (b - a);
    step.mean_specific_force_frd_mps2 += w * samples_[i].specific_force_frd_mps2;
    step.mean_angular_rate_frd_radps += w * samples_[i].angular_rate_frd_radps;
  }
  return step;
}

StrapdownStepInfo strapdownStep(const ImuStep& step, InsState& s) {
  const double dt = step.dt();
  StrapdownStepInfo info;
  info.dt_s = dt;
  info.mean_specific_force_frd_mps2 = step.mean_specific_force_frd_mps2;
  info.mean_angular_rate_frd_radps = step.mean_angular_rate_frd_radps;
  if (!(dt > 0.0)) return info;

  const BodyIncrements inc = bodyIncrements(step);
  const Eigen::Matrix3d c_nb_start = s.q_ned_from_frd.toRotationMatrix();
  const Eigen::Vector3d v_start = s.velocity_ned_mps;

  // 1. Velocity: first pass with frame rates at the start point gives the mid velocity and
  //    position; the second pass uses the mid-point rates and gravity.
  const LocalFrameRates at_start = localFrameRates(s.latitude_rad, s.height_m, v_start);
  const Eigen::Vector3d dv_first = velocityChange(inc, c_nb_start, at_start, v_start, dt);
  Eigen::Vector3d v_mid = v_start + 0.5 * dv_first;
  const double half_dt = 0.5 * dt;
  const double lat_mid =
      s.latitude_rad + v_mid.x() * half_dt / (at_start.radii.meridian_m + s.height_m);
  const double h_mid = s.height_m - v_mid.z() * half_dt;
  const LocalFrameRates mid_v = localFrameRates(lat_mid, h_mid, v_mid);
  const Eigen::Vector3d v_end = v_start + velocityChange(inc, c_nb_start, mid_v, v_mid, dt);

  // 2. Position with the mean velocity and the radii at the mid-point.
  v_mid = 0.5 * (v_start + v_end);
  const EarthRadii radii_first = earthRadii(s.latitude_rad);
  const double dlat_first = v_mid.x() * dt / (radii_first.meridian_m + h_mid);
  const double lat_mid_pos = s.latitude_rad + 0.5 * dlat_first;
  const EarthRadii radii_mid = earthRadii(lat_mid_pos);
  const double lat_end = s.latitude_rad + v_mid.x() * dt / (radii_mid.meridian_m + h_mid);
  const double lat_mean = 0.5 * (s.latitude_rad + lat_end);
  const double lon_end =
      s.longitude_rad +
      v_mid.y() * dt / ((radii_mid.prime_vertical_m + h_mid) * std::cos(lat_mean));
  const double h_end = s.height_m - v_mid.z() * dt;

  // 3. Attitude: body rotation on the right, navigation-frame rotation on the left.
  const LocalFrameRates mid_att = localFrameRates(lat_mean, 0.5 * (s.height_m + h_end), v_mid);
  const Eigen::Vector3d nav_rotation = (mid_att.earth_rate_ned + mid_att.transport_rate_ned) * dt;
  s.q_ned_from_frd = (quaternionFromRotationVector(-nav_rotation) * s.q_ned_from_frd *
                      quaternionFromRotationVector(inc.rotation_rad))
                         .normalized();
  s.velocity_ned_mps = v_end;
  s.latitude_rad = lat_end;
  s.longitude_rad = lon_end;
  s.height_m = h_end;
  s.t = step.end.t;
  return info;
}

}  // namespace ins_ndt_fdie::ins
