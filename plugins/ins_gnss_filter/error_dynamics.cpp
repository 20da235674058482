/** @brief Linearized INS error dynamics (position in NED metres, phi-angle attitude error). */
#include "error_dynamics.h"

#include <ins_ndt_fdie/earth_model.h>

#include <cmath>

namespace ins_ndt_fdie::ins {

// Error dynamics for dx = true - nominal (Shin 2005 / Groves ch. 14, phi-angle form):
// d(dr)/dt   = Frr dr + dv
// d(dv)/dt   = Fvr dr + Fvv dv - [f^n x] phi - C dba - C diag(f) dsa
// d(phi)/dt  = -(d w_ie + d w_en) - w_in x phi - C dbg - C diag(w) dsg
// with d w_en = Fwv dv + Fwr dr and d w_ie = Fier dr (ellipsoid radii taken as constant).
ErrorDynamicsBlocks errorDynamicsBlocks(const InsState& s, const StrapdownStepInfo& step) {
  const EarthRadii radii = earthRadii(s.latitude_rad);
  const double rm = radii.meridian_m + s.height_m;
  const double rn = radii.prime_vertical_m + s.height_m;
  const double tan_lat = std::tan(s.latitude_rad);
  const double sin_lat = std::sin(s.latitude_rad);
  const double cos_lat = std::cos(s.latitude_rad);
  const Eigen::Vector3d& v = s.velocity_ned_mps;
  const double vn = v.x(), ve = v.y(), vd = v.z();
  const double omega = kEarthRotationRate_radps;

  Eigen::Matrix3d fwv, fwr, fier;
  fwv << 0.0, 1.0 / rn, 0.0, -1.0 / rm, 0.0, 0.0, 0.0, -tan_lat / rn, 0.0;
  fwr << 0.0, 0.0, ve / (rn * rn), 0.0, 0.0, -vn / (rm * rm), -ve / (rm * rn * cos_lat * cos_lat),
      0.0, -ve * tan_lat / (rn * rn);
  fier << -omega * sin_lat / rm, 0.0, 0.0, 0.0, 0.0, 0.0, -omega * cos_lat / rm, 0.0, 0.0;

  const Eigen::Vector3d w_ie = earthRateNed_radps(s.latitude_rad);
  const Eigen::Vector3d w_en = transportRateNed_radps(s.latitude_rad, s.height_m, v, radii);
  const Eigen::Matrix3d c_nb = s.q_ned_from_frd.toRotationMatrix();
  const Eigen::Vector3d f_ned = c_nb * step.mean_specific_force_frd_mps2;

  ErrorDynamicsBlocks b;
  b.rr << -vd / rm, 0.0, vn / rm, ve * tan_lat / rn, -(vd + vn * tan_lat) / rn, ve / rn, 0.0, 0.0,
      0.0;
  const Eigen::Matrix3d v_skew = skew(v);
  b.vr = v_skew * (2.0 * fier + fwr);
  // Gravity grows downward with depth: dg_D = -(dg/dh) * dr_D (the vertical instability).
  b.vr(2, 2) -= normalGravityHeightGradient_per_s2(s.latitude_rad, s.height_m);
  b.vv = -skew(2.0 * w_ie + w_en) + v_skew * fwv;
  b.v_att = -skew(f_ned);
  b.v_accel_bias = -c_nb;
  b.v_accel_scale = -c_nb * step.mean_specific_force_frd_mps2.asDiagonal();
  b.att_r = -(fier + fwr);
  b.att_v = -fwv;
  b.att_att = -skew(w_ie + w_en);
  b.att_gyro_bias = -c_nb;
  b.att_gyro_scale = -c_nb * step.mean_angular_rate_frd_radps.asDiagonal();
  return b;
}

namespace {

double decayRate(double time_constant_s, SensorErrorProcess process) {
  if (process == SensorErrorProcess::kRandomWalk || !(time_constant_s > 0.0)) return 0.0;
  return 1.0 / time_constant_s;
}

}  // namespace

Eigen::Vector3d gnssErrorNoiseDensity(const ProcessNoise& n) {
  if (!(n.gnss_error_time_constant_s > 0.0)) return Eigen::Vector3d::Zero();
  return 2.0 * n.gnss_error_variance_ned_m2.cwiseMax(0.0) / n.gnss_error_time_constant_s;
}

ErrorVector continuousNoiseDiagonal(const ProcessNoise& n) {
  auto gauss_markov_density = [](double sigma, double tau) {
    return tau > 0.0 ? 2.0 * sigma * sigma / tau : 0.0;
  };
  ErrorVector q = ErrorVector::Zero();
  q.segment<3>(StateIndex::kVelocity)
      .setConstant(std::pow(n.accel_noise_density_mps2_per_sqrt_hz, 2));
  q.segment<3>(StateIndex::kAttitude)
      .setConstant(std::pow(n.gyro_noise_density_radps_per_sqrt_hz, 2));
  q.segment<3>(StateIndex::kAccelBias)
      .setConstant(gauss_markov_density(n.accel_bias_sigma_mps2, n.accel_bias_time_constant_s));
  q.segment<3>(StateIndex::kGyroBias)
      .setConstant(gauss_markov_density(n.gyro_bias_sigma_radps, n.gyro_bias_time_constant_s));
  q.segment<3>(StateIndex::kAccelScale)
      .setConstant(gauss_markov_density(n.accel_scale_sigma, n.scale_time_constant_s));
  q.segment<3>(StateIndex::kGyroScale)
      .setConstant(gauss_markov_density(n.gyro_scale_sigma, n.scale_time_constant_s));
  q(StateIndex::kSpeedScale) = std::pow(n.speed_scale_random_walk_per_sqrt_s, 2);
  q.segment<3>(StateIndex::kGnssError) = gnssErrorNoiseDensity(n);
  return q;
}

void TransitionAccumulator::reset() {
  for (Eigen::Matrix3d* block :
       {&integrated_.rr, &integrated_.vr, &integrated_.vv, &integrated_.v_att,
        &integrated_.v_accel_bias, &integrated_.v_accel_scale, &integrated_.att_r,
        &integrated_.att_v, &integrated_.att_att, &integrated_.att_gyro_bias,
        &integrated_.att_gyro_scale}) {
    block->setZero();
  }
  duration_s_ = 0.0;
  step_count_ = 0;
}

void TransitionAccumulator::addStep(const InsState& state, const StrapdownStepInfo& step) {
  const double dt = step.dt_s;
  if (!(dt > 0.0)) return;
  const ErrorDynamicsBlocks f = errorDynamicsBlocks(state, step);
  ErrorDynamicsBlocks& s = integrated_;
  s.rr += dt * f.rr;
  s.vr += dt * f.vr;
  s.vv += dt * f.vv;
  s.v_att += dt * f.v_att;
  s.v_accel_bias += dt * f.v_accel_bias;
  s.v_accel_scale += dt * f.v_accel_scale;
  s.att_r += dt * f.att_r;
  s.att_v += dt * f.att_v;
  s.att_att += dt * f.att_att;
  s.att_gyro_bias += dt * f.att_gyro_bias;
  s.att_gyro_scale += dt * f.att_gyro_scale;
  duration_s_ += dt;
  ++step_count_;
}

CovarianceMatrix TransitionAccumulator::multiplyByIntegratedF(const CovarianceMatrix& m) const {
  using Rows = Eigen::Matrix<double, 3, kStateCount>;
  const ErrorDynamicsBlocks& b = integrated_;
  const auto row = [&m](int first) { return m.middleRows<3>(first); };
  const Rows r = row(StateIndex::kPosition), v = row(StateIndex::kVelocity),
             a = row(StateIndex::kAttitude);
  // lazyProduct: coefficient-based 3x3 * 3xN products (Eigen would route 3+N+3 >= 20 to
  // its blocked GEMM, whose packing costs more than the arithmetic at this size).
  CovarianceMatrix out;
  out.middleRows<3>(StateIndex::kPosition) = b.rr.lazyProduct(r) + duration_s_ * v;
  out.middleRows<3>(StateIndex::kVelocity) =
      b.vr.lazyProduct(r) + b.vv.lazyProduct(v) + b.v_att.lazyProduct(a) +
      b.v_accel_bias.lazyProduct(row(StateIndex::kAccelBias)) +
      b.v_accel_scale.lazyProduct(row(StateIndex::kAccelScale));
  out.middleRows<3>(StateIndex::kAttitude) =
      b.att_r.lazyProduct(r) + b.att_v.lazyProduct(v) + b.att_att.lazyProduct(a) +
      b.att_gyro_bias.lazyProduct(row(StateIndex::kGyroBias)) +
      b.att_gyro_scale.lazyProduct(row(StateIndex::kGyroScale));
  // Sensor errors only decay (d/dt x = -x / tau).
  const auto decay_rows = [&](int first, double tau) {
    out.middleRows<3>(first) = -duration_s_ * decayRate(tau, noise_.process) * row(first);
  };
  decay_rows(StateIndex::kAccelBias, noise_.accel_bias_time_constant_s);
  decay_rows(StateIndex::kGyroBias, noise_.gyro_bias_time_constant_s);
  decay_rows(StateIndex::kAccelScale, noise_.scale_time_constant_s);
  decay_rows(StateIndex::kGyroScale, noise_.scale_time_constant_s);
  out.row(StateIndex::kSpeedScale).setZero();
  out.middleRows<2>(StateIndex::kMounting).setZero();  // a constant boresight
  // The correlated GNSS error decays whatever the IMU's sensor-error process.
  const double gnss_decay =
      noise_.gnss_error_time_constant_s > 0.0 ? 1.0 / noise_.gnss_error_time_constant_s : 0.0;
  out.middleRows<3>(StateIndex::kGnssError) =
      -duration_s_ * gnss_decay * row(StateIndex::kGnssError);
  return out;
}

CovarianceMatrix TransitionAccumulator::phi() const {
  if (step_count_ == 0) return CovarianceMatrix::Identity();
  const CovarianceMatrix s = multiplyByIntegratedF(CovarianceMatrix::Identity());
  CovarianceMatrix phi = CovarianceMatrix::Identity() + s + 0.5 * multiplyByIntegratedF(s);
  return phi;
}

}  // namespace ins_ndt_fdie::ins
