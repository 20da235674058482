/** @brief IMU generator: exact strapdown inverse on WGS84 plus seeded sensor errors. */
#include "imu_generator.h"

#include <ins_ndt_fdie/earth_model.h>

#include <GeographicLib/Geocentric.hpp>

#include <cmath>

namespace ins_ndt_fdie::sim {
namespace {

Eigen::Matrix3d enuFromEcefRotation(double lat_rad, double lon_rad) {
  const double sl = std::sin(lat_rad), cl = std::cos(lat_rad);
  const double so = std::sin(lon_rad), co = std::cos(lon_rad);
  Eigen::Matrix3d r;
  r << -so, co, 0.0, -sl * co, -sl * so, cl, cl * co, cl * so, sl;
  return r;
}

}  // namespace

ImuGeneratorParams ImuGeneratorParams::noiseFree(double rate_hz) {
  ImuGeneratorParams p;
  p.rate_hz = rate_hz;
  p.white_noise = p.bias_instability = p.turn_on_bias = p.scale_factor = false;
  return p;
}

ImuGenerator::ImuGenerator(const Geodetic& datum, const ImuGeneratorParams& params)
    : params_(params), sigmas_(ins::toSi(params.errors)), rng_(params.seed) {
  const GeographicLib::Geocentric& earth = GeographicLib::Geocentric::WGS84();
  earth.Forward(datum.latitude_deg, datum.longitude_deg, datum.height_m, datum_ecef_m_.x(),
                datum_ecef_m_.y(), datum_ecef_m_.z());
  ecef_from_map_ =
      enuFromEcefRotation(datum.latitude_deg * ins::kDegToRad, datum.longitude_deg * ins::kDegToRad)
          .transpose();
  // Draw order fixed so that a seed always gives the same sensor.
  if (params_.turn_on_bias) {
    accel_turn_on_ = gaussian3(sigmas_.accel_turn_on_bias_mps2);
    gyro_turn_on_ = gaussian3(sigmas_.gyro_turn_on_bias_radps);
  }
  if (params_.bias_instability) {  // start in the stationary distribution
    accel_gauss_markov_ = gaussian3(sigmas_.accel_bias_instability_mps2);
    gyro_gauss_markov_ = gaussian3(sigmas_.gyro_bias_instability_radps);
  }
  if (params_.scale_factor) {
    errors_.accel_scale = gaussian3(sigmas_.accel_scale_factor);
    errors_.gyro_scale = gaussian3(sigmas_.gyro_scale_factor);
  }
  errors_.accel_bias_flu_mps2 = accel_turn_on_ + accel_gauss_markov_;
  errors_.gyro_bias_flu_radps = gyro_turn_on_ + gyro_gauss_markov_;
}

Eigen::Vector3d ImuGenerator::gaussian3(double sigma) {
  const double x = normal_(rng_), y = normal_(rng_), z = normal_(rng_);
  return sigma * Eigen::Vector3d(x, y, z);
}

ImuSample ImuGenerator::idealSample(const TrajectorySample& truth) const {
  const Eigen::Vector3d r_ecef = datum_ecef_m_ + ecef_from_map_ * truth.position_enu_m;
  const Eigen::Vector3d v_ecef = ecef_from_map_ * truth.velocity_enu_mps;
  const Eigen::Vector3d a_ecef = ecef_from_map_ * truth.acceleration_enu_mps2;
  double lat_deg, lon_deg, h;
  GeographicLib::Geocentric::WGS84().Reverse(r_ecef.x(), r_ecef.y(), r_ecef.z(), lat_deg, lon_deg,
                                             h);
  const double lat = lat_deg * ins::kDegToRad, lon = lon_deg * ins::kDegToRad;
  const Eigen::Vector3d up_ecef(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon),
                                std::sin(lat));
  const Eigen::Vector3d earth_rate_ecef(0.0, 0.0, ins::kEarthRotationRate_radps);
  // r'' = f - 2 w_ie x r' + g with g = -gamma * up (normal gravity incl. centrifugal).
  const Eigen::Vector3d f_ecef =
      a_ecef + 2.0 * earth_rate_ecef.cross(v_ecef) + ins::normalGravity_mps2(lat, h) * up_ecef;
  const Eigen::Matrix3d ecef_from_body = ecef_from_map_ * truth.q_enu_from_flu.toRotationMatrix();
  ImuSample s;
  s.t = truth.t;
  s.specific_force_mps2 = ecef_from_body.transpose() * f_ecef;
  s.angular_rate_radps =
      truth.angular_rate_flu_radps + ecef_from_body.transpose() * earth_rate_ecef;
  return s;
}

ImuSample ImuGenerator::sample(const TrajectorySample& truth) {
  ImuSample s = idealSample(truth);
  const double dt = has_last_ ? truth.t - last_t_ : 0.0;
  last_t_ = truth.t;
  has_last_ = true;
  if (params_.bias_instability && dt > 0.0) {
    const auto advance = [this, dt](Eigen::Vector3d& state, double sigma, double tau) {
      const double phi = std::exp(-dt / tau);
      state = phi * state + gaussian3(sigma * std::sqrt(1.0 - phi * phi));
    };
    advance(accel_gauss_markov_, sigmas_.accel_bias_instability_mps2,
            sigmas_.accel_bias_correlation_time_s);
    advance(gyro_gauss_markov_, sigmas_.gyro_bias_instability_radps,
            sigmas_.gyro_bias_correlation_time_s);
  }
  errors_.accel_bias_flu_mps2 = accel_turn_on_ + accel_gauss_markov_;
  errors_.gyro_bias_flu_radps = gyro_turn_on_ + gyro_gauss_markov_;
  s.specific_force_mps2 =
      (Eigen::Vector3d::Ones() + errors_.accel_scale).cwiseProduct(s.specific_force_mps2) +
      errors_.accel_bias_flu_mps2;
  s.angular_rate_radps =
      (Eigen::Vector3d::Ones() + errors_.gyro_scale).cwiseProduct(s.angular_rate_radps) +
      errors_.gyro_bias_flu_radps;
  if (params_.white_noise) {
    // A white density q [unit/sqrt(Hz)] sampled at rate fs has per-sample sigma q sqrt(fs).
    const double root_rate = std::sqrt(params_.rate_hz);
    s.specific_force_mps2 += gaussian3(sigmas_.accel_noise_density_mps2_per_sqrt_hz * root_rate);
    s.angular_rate_radps += gaussian3(sigmas_.gyro_noise_density_radps_per_sqrt_hz * root_rate);
  }
  return s;
}

std::vector<ImuSample> ImuGenerator::generate(const KinematicTrajectory& trajectory, Time t0,
                                              Time t1) {
  std::vector<ImuSample> samples;
  const long count = static_cast<long>(std::floor((t1 - t0) * params_.rate_hz + 1e-9)) + 1;
  samples.reserve(count);
  for (long k = 0; k < count; ++k) {
    samples.push_back(sample(trajectory.at(t0 + static_cast<double>(k) / params_.rate_hz)));
  }
  return samples;
}

}  // namespace ins_ndt_fdie::sim
