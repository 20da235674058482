/** @brief GNSS generator: seeded error processes on the true antenna position and velocity. */
#include "gnss_generator.h"

#include <cmath>

namespace ins_ndt_fdie::sim {

GnssGenerator::GnssGenerator(const Geodetic& datum, const GnssGeneratorParams& params)
    : params_(params),
      local_cartesian_(datum.latitude_deg, datum.longitude_deg, datum.height_m),
      rng_(params.seed) {
  multipath_enu_m_ =
      gaussianEnu(params_.multipath_sigma_horizontal_m, params_.multipath_sigma_vertical_m);
}

Eigen::Vector3d GnssGenerator::gaussianEnu(double sigma_horizontal, double sigma_vertical) {
  const double e = normal_(rng_), n = normal_(rng_), u = normal_(rng_);
  return {sigma_horizontal * e, sigma_horizontal * n, sigma_vertical * u};
}

GnssEpoch GnssGenerator::epoch(const TrajectorySample& truth, double dt) {
  const Eigen::Vector3d lever_flu(params_.lever_arm_imu_to_gnss_m.at(0),
                                  params_.lever_arm_imu_to_gnss_m.at(1),
                                  params_.lever_arm_imu_to_gnss_m.at(2));
  GnssEpoch out;
  out.true_antenna_enu_m = truth.position_enu_m + truth.q_enu_from_flu * lever_flu;
  const Eigen::Vector3d antenna_velocity_enu =
      truth.velocity_enu_mps + truth.q_enu_from_flu * truth.angular_rate_flu_radps.cross(lever_flu);

  // Multipath: first-order Gauss-Markov, exact discretization.
  const double phi = std::exp(-dt / params_.multipath_time_constant_s);
  const double drive = std::sqrt(std::max(0.0, 1.0 - phi * phi));
  multipath_enu_m_ =
      phi * multipath_enu_m_ + gaussianEnu(params_.multipath_sigma_horizontal_m * drive,
                                           params_.multipath_sigma_vertical_m * drive);
  // NLOS: scheduled episodes, plus random ones with a random horizontal direction.
  Eigen::Vector3d nlos_offset = Eigen::Vector3d::Zero();
  for (const NlosEvent& event : params_.scheduled_nlos) {
    if (event.window.contains(truth.t)) {
      nlos_offset += event.offset_enu_m;
      out.nlos = true;
    }
  }
  if (random_nlos_active_ && !random_nlos_.window.contains(truth.t)) random_nlos_active_ = false;
  if (!random_nlos_active_ && uniform_(rng_) < params_.nlos_probability_per_epoch) {
    const double direction = 2.0 * M_PI * uniform_(rng_);
    random_nlos_.window = {truth.t, params_.nlos_duration_s};
    random_nlos_.offset_enu_m =
        params_.nlos_jump_m * Eigen::Vector3d(std::cos(direction), std::sin(direction), 0.5);
    random_nlos_active_ = true;
  }
  if (random_nlos_active_) {
    nlos_offset += random_nlos_.offset_enu_m;
    out.nlos = true;
  }
  out.position_error_enu_m =
      gaussianEnu(params_.white_sigma_horizontal_m, params_.white_sigma_vertical_m) +
      multipath_enu_m_ + nlos_offset;

  const Eigen::Vector3d measured = out.true_antenna_enu_m + out.position_error_enu_m;
  GnssFix& fix = out.fix;
  fix.t = truth.t;
  local_cartesian_.Reverse(measured.x(), measured.y(), measured.z(), fix.latitude_deg,
                           fix.longitude_deg, fix.height_m);
  fix.status = params_.status;
  fix.covariance_known = params_.report_covariance;
  const double h2 = params_.reported_sigma_horizontal_m * params_.reported_sigma_horizontal_m;
  const double v2 = params_.reported_sigma_vertical_m * params_.reported_sigma_vertical_m;
  fix.covariance_enu_m2 = Eigen::Vector3d(h2, h2, v2).asDiagonal();

  // Velocity is expressed in the local ENU at the antenna; over the few km of a test the
  // difference to the map axes (< 1e-3 rad) is far below the noise.
  out.velocity.t = truth.t;
  out.velocity.velocity_enu_mps =
      antenna_velocity_enu +
      gaussianEnu(params_.velocity_white_sigma_mps, params_.velocity_white_sigma_mps);
  out.velocity.covariance_known = params_.report_covariance;
  out.velocity.covariance_enu_m2ps2 =
      Eigen::Matrix3d::Identity() * std::pow(params_.reported_velocity_sigma_mps, 2);
  return out;
}

std::vector<GnssEpoch> GnssGenerator::generate(const KinematicTrajectory& trajectory, Time t0,
                                               Time t1) {
  std::vector<GnssEpoch> epochs;
  const long count = static_cast<long>(std::floor((t1 - t0) * params_.rate_hz + 1e-9)) + 1;
  const double dt = 1.0 / params_.rate_hz;
  for (long k = 0; k < count; ++k) {
    const Time t = t0 + static_cast<double>(k) * dt;
    GnssEpoch e = epoch(trajectory.at(t), dt);  // error processes run through outages too
    bool in_outage = false;
    for (const TimeWindow& outage : params_.outages) in_outage = in_outage || outage.contains(t);
    if (!in_outage) epochs.push_back(e);
  }
  return epochs;
}

}  // namespace ins_ndt_fdie::sim
