/**
 * @brief The INS/GNSS filter with a consumer IMU and the aids of a real car (10 Hz fixes with
 * a nominal covariance, speed-and-course GNSS velocities, CAN speed): on a hilly road the zero
 * up velocities must not pull the height off the fixes, and a late speed signal is fused at
 * the time it describes.
 */
#include "gnss_generator.h"
#include "imu_generator.h"
#include "ins_gnss_core.h"
#include "reference_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace ins_ndt_fdie {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Geodetic kOrigin{37.72, -122.47, 30.0};

/** 60 s north at 20 m/s over crests and dips (height 8 sin(2 pi t / 40) m, up to 1.3 m/s up
 *  and a 3.6 deg grade), the body pitched with the road. */
Trajectory hillyHighway() {
  Trajectory epochs;
  for (int k = 0; k <= 700; ++k) {
    const double t = 0.1 * k;
    const double w = 2.0 * kPi / 40.0;
    TrajectoryRecord r;
    r.time_s = t;
    r.position = {kOrigin.latitude_deg + 20.0 * t / 111000.0, kOrigin.longitude_deg,
                  kOrigin.height_m + 8.0 * std::sin(w * t)};
    const double up_mps = 8.0 * w * std::cos(w * t);
    r.vel_east_mps = 0.0;
    r.vel_north_mps = 20.0;
    r.vel_up_mps = up_mps;
    r.roll_deg = 0.0;
    r.pitch_deg = std::atan2(up_mps, 20.0) * 180.0 / kPi;
    r.heading_deg = 0.0;
    epochs.push_back(r);
  }
  return epochs;
}

struct HeightErrors {
  double filter_rmse_m = 0.0;
  double fixes_rmse_m = 0.0;
  double filter_2d_rmse_m = 0.0;
  double speed_latency_s = 0.0;          ///< the filter's at the end (configured or estimated)
  double gnss_velocity_latency_s = 0.0;  ///< likewise
};

struct DriveOptions {
  std::string gnss_velocity_vertical = "auto";
  double speed_delay_s = 0.0;                ///< the CAN speed is stamped this late
  double configured_latency_s = 0.0;         ///< vehicle_speed_latency_s
  std::string speed_latency_mode = "fixed";  ///< vehicle_speed_latency
  double gnss_velocity_delay_s = 0.0;        ///< the GNSS velocity describes this much earlier
  std::string gnss_velocity_latency_mode = "fixed";  ///< gnss_velocity_latency
  bool use_vehicle_speed = true;
  double speed_accel_amplitude_mps2 = 0.0;  ///< speed 20 + A/w sin(w t): accelerates and brakes
};

/** 60 s of road; `speed_accel_amplitude_mps2` > 0 modulates the speed (period 20 s). */
Trajectory road(double accel_amplitude_mps2) {
  Trajectory epochs = hillyHighway();
  const double w = 2.0 * kPi / 20.0;
  double north_m = 0.0;
  for (size_t k = 0; k < epochs.size(); ++k) {
    const double t = epochs[k].time_s;
    const double speed = 20.0 + accel_amplitude_mps2 / w * std::sin(w * t);
    if (k > 0) north_m += 0.5 * (speed + epochs[k - 1].vel_north_mps) * 0.1;
    epochs[k].vel_north_mps = speed;
    epochs[k].position.latitude_deg = kOrigin.latitude_deg + north_m / 111000.0;
    epochs[k].pitch_deg = std::atan2(epochs[k].vel_up_mps, speed) * 180.0 / kPi;
  }
  return epochs;
}

/** Height RMSE over 10-60 s of the filter and of the fixes it fuses (and the 2D RMSE). */
HeightErrors heightErrors(const DriveOptions& o) {
  const Datum datum = Datum::fromOrigin(kOrigin);
  const sim::ReferenceTrajectory road(ins_ndt_fdie::road(o.speed_accel_amplitude_mps2), datum);
  sim::ImuGeneratorParams imu_params;
  imu_params.errors = ins::consumerGradeMems();
  imu_params.seed = 5;
  const std::vector<ImuSample> imu =
      sim::ImuGenerator(kOrigin, imu_params).generate(road, 0.0, 60.0);
  sim::GnssGeneratorParams gnss_params;  // a u-blox at 10 Hz with the nominal 2 m / 4 m
  gnss_params.white_sigma_horizontal_m = 0.3;
  gnss_params.white_sigma_vertical_m = 0.5;
  gnss_params.reported_sigma_horizontal_m = 2.0;
  gnss_params.reported_sigma_vertical_m = 4.0;
  gnss_params.reported_velocity_sigma_mps = 0.5;
  gnss_params.seed = 6;
  std::vector<sim::GnssEpoch> gnss =
      sim::GnssGenerator(kOrigin, gnss_params).generate(road, 0.0, 60.0);
  for (sim::GnssEpoch& e : gnss) {  // speed and course only (NMEA RMC): up reported as 0
    if (o.gnss_velocity_delay_s > 0.0 && e.velocity.t >= o.gnss_velocity_delay_s)
      e.velocity.velocity_enu_mps +=
          road.at(e.velocity.t - o.gnss_velocity_delay_s).velocity_enu_mps -
          road.at(e.velocity.t).velocity_enu_mps;
    e.velocity.velocity_enu_mps.z() = 0.0;
    e.velocity.covariance_enu_m2ps2(2, 2) = 1.0;
  }
  ins::InsGnssParams params;
  params.imu_grade = "consumer";
  params.imu_mounting_sigma_deg = 3.0;
  params.gnss_velocity_vertical = o.gnss_velocity_vertical;
  params.vehicle_speed_latency_s = o.configured_latency_s;
  params.vehicle_speed_latency = o.speed_latency_mode;
  params.gnss_velocity_latency = o.gnss_velocity_latency_mode;
  params.use_vehicle_speed = o.use_vehicle_speed;
  ins::InsGnssCore core(params);
  core.setDatum(kOrigin);
  core.initializeFromReference(road.at(0.0).navState());
  std::mt19937_64 rng(7);
  std::normal_distribution<double> speed_noise(0.0, 0.05);
  double filter_sum = 0.0, fixes_sum = 0.0, horizontal_sum = 0.0;
  int filter_count = 0, fixes_count = 0;
  size_t g = 0;
  std::vector<double> truth_speeds;
  for (const ImuSample& sample : imu) {
    while (g < gnss.size() && gnss[g].fix.t <= sample.t) {
      core.processGnssFix(gnss[g].fix);
      core.processGnssVelocity(gnss[g].velocity);
      if (gnss[g].fix.t >= 10.0) {
        fixes_sum += std::pow(gnss[g].position_error_enu_m.z(), 2);
        ++fixes_count;
      }
      ++g;
    }
    core.processImu(sample);
    const sim::TrajectorySample truth = road.at(sample.t);
    truth_speeds.push_back(truth.velocity_enu_mps.norm());  // at the 100 Hz IMU epochs
    if (std::lround(sample.t * 100.0) % 2 == 0) {           // 50 Hz CAN speed
      WheelSpeed w;
      w.t = sample.t;
      const size_t delay = static_cast<size_t>(std::lround(o.speed_delay_s * 100.0));
      const double true_speed =
          truth_speeds[truth_speeds.size() > delay ? truth_speeds.size() - 1 - delay : 0];
      w.speed_mps = true_speed + speed_noise(rng);
      core.processWheelSpeed(w);
    }
    if (sample.t >= 10.0 && core.navState()) {
      const Eigen::Vector3d e = core.navState()->position_enu_m - truth.position_enu_m;
      filter_sum += e.z() * e.z();
      horizontal_sum += e.head<2>().squaredNorm();
      ++filter_count;
    }
  }
  EXPECT_GT(filter_count, 4000);
  EXPECT_GT(fixes_count, 400);
  return {std::sqrt(filter_sum / std::max(filter_count, 1)),
          std::sqrt(fixes_sum / std::max(fixes_count, 1)),
          std::sqrt(horizontal_sum / std::max(filter_count, 1)), core.vehicleSpeedLatency_s(),
          core.gnssVelocityLatency_s()};
}

TEST(InsGnssVerticalTest, SpeedAndCourseVelocitiesDoNotPullTheHeightToLevel) {
  DriveOptions fuse;
  fuse.gnss_velocity_vertical = "fuse";
  const HeightErrors fused = heightErrors(fuse);
  const HeightErrors automatic = heightErrors(DriveOptions{});
  std::printf(
      "[ measured ] height RMSE, hilly road, consumer IMU: up 0 fused %.3f m, "
      "skipped (auto) %.3f m, fixes %.3f m\n",
      fused.filter_rmse_m, automatic.filter_rmse_m, automatic.fixes_rmse_m);
  // The fault: a zero up velocity fused at 10 Hz holds the vertical velocity near level on
  // every grade, and the height leaves the fixes that are four times better than reported.
  EXPECT_GT(fused.filter_rmse_m, automatic.fixes_rmse_m);
  // Skipped, the height follows the fixes and the IMU smooths their noise.
  EXPECT_LT(automatic.filter_rmse_m, automatic.fixes_rmse_m);
}

TEST(InsGnssVerticalTest, ALateSpeedIsFusedAtTheTimeItDescribes) {
  // Speed +-1.5 m/s² every 20 s, CAN speed 0.1 s late (0.15 m/s off at the peaks, against its
  // 0.1 m/s sigma): fused at its stamp it drags the along-track position; with the latency
  // configured the filter is within 25 % of a punctual speed.
  DriveOptions punctual;
  punctual.speed_accel_amplitude_mps2 = 1.5;
  DriveOptions late = punctual;
  late.speed_delay_s = 0.1;
  DriveOptions compensated = late;
  compensated.configured_latency_s = 0.1;
  const double on_time = heightErrors(punctual).filter_2d_rmse_m;
  const double at_stamp = heightErrors(late).filter_2d_rmse_m;
  const double shifted = heightErrors(compensated).filter_2d_rmse_m;
  std::printf(
      "[ measured ] 2D RMSE with the speed punctual %.3f m, 0.1 s late at its stamp "
      "%.3f m, with vehicle_speed_latency_s 0.1 %.3f m\n",
      on_time, at_stamp, shifted);
  EXPECT_GT(at_stamp, 2.0 * on_time);
  EXPECT_LT(shifted, 1.25 * on_time);
}

/** One drive three ways: punctual, with a late measurement fused at its stamp (`make_late`), and
 *  late with its latency estimated online (`make_late`, then `make_estimated`). */
struct LateMeasurementRuns {
  HeightErrors on_time, at_stamp, online;
};
LateMeasurementRuns lateMeasurementRuns(const DriveOptions& punctual,
                                        const std::function<void(DriveOptions&)>& make_late,
                                        const std::function<void(DriveOptions&)>& make_estimated) {
  DriveOptions late = punctual;
  make_late(late);
  DriveOptions estimated = late;
  make_estimated(estimated);
  return {heightErrors(punctual), heightErrors(late), heightErrors(estimated)};
}

TEST(InsGnssVerticalTest, TheSpeedLatencyIsEstimatedOnline) {
  // The same late speed with vehicle_speed_latency: estimate and no latency configured: the
  // fit of the speed's changes against the propagated velocity finds the 0.1 s within 0.025 s.
  // It is adopted only once its sigma is below 0.02 s, so the first part of the drive runs
  // uncompensated: measured 0.227 m against 0.314 m at the stamp and 0.064 m configured.
  DriveOptions punctual;
  punctual.speed_accel_amplitude_mps2 = 1.5;
  const auto [on_time, at_stamp, online] = lateMeasurementRuns(
      punctual, [](DriveOptions& o) { o.speed_delay_s = 0.1; },
      [](DriveOptions& o) { o.speed_latency_mode = "estimate"; });
  std::printf(
      "[ measured ] 2D RMSE with the speed punctual %.3f m, 0.1 s late at its stamp %.3f m, "
      "with the latency estimated online %.3f m (estimate %.3f s)\n",
      on_time.filter_2d_rmse_m, at_stamp.filter_2d_rmse_m, online.filter_2d_rmse_m,
      online.speed_latency_s);
  EXPECT_NEAR(online.speed_latency_s, 0.1, 0.025);
  EXPECT_LT(online.filter_2d_rmse_m, 0.85 * at_stamp.filter_2d_rmse_m);
}

TEST(InsGnssVerticalTest, ALateGnssVelocityIsFusedAtTheTimeItDescribes) {
  // Without a CAN speed, GNSS velocities 0.3 s late (a receiver that filters its velocity):
  // fused at their stamp they drag the along-track position while the car accelerates and
  // brakes; with gnss_velocity_latency: estimate the filter finds the delay itself.
  DriveOptions punctual;
  punctual.speed_accel_amplitude_mps2 = 1.5;
  punctual.use_vehicle_speed = false;
  const auto [on_time, at_stamp, online] = lateMeasurementRuns(
      punctual, [](DriveOptions& o) { o.gnss_velocity_delay_s = 0.3; },
      [](DriveOptions& o) { o.gnss_velocity_latency_mode = "estimate"; });
  std::printf(
      "[ measured ] 2D RMSE, GNSS velocity punctual %.3f m, 0.3 s late at its stamp %.3f m, "
      "latency estimated online %.3f m (estimate %.3f s)\n",
      on_time.filter_2d_rmse_m, at_stamp.filter_2d_rmse_m, online.filter_2d_rmse_m,
      online.gnss_velocity_latency_s);
  EXPECT_GT(at_stamp.filter_2d_rmse_m, 1.5 * on_time.filter_2d_rmse_m);
  EXPECT_NEAR(online.gnss_velocity_latency_s, 0.3, 0.03);
  // Adopted late in the drive (sigma limit), so the gain is partial: 0.582 vs 0.677 m measured.
  EXPECT_LT(online.filter_2d_rmse_m, 0.95 * at_stamp.filter_2d_rmse_m);
}

}  // namespace
}  // namespace ins_ndt_fdie
