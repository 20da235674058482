/** @brief Unit tests of the vehicle constraints: ZUPT, ZIHR, NHC, vehicle speed, mounting. */
#include "ins_filter_test_support.h"

#include <chi2.h>
#include <error_state_ekf.h>
#include <frame_boundary.h>
#include <gnss_generator.h>
#include <imu_generator.h>
#include <initial_alignment.h>
#include <ins_gnss_core.h>
#include <ins_ndt_fdie/imu_grades.h>
#include <kinematic_trajectory.h>
#include <measurement_models.h>
#include <strapdown.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace ins_ndt_fdie {
namespace {

using namespace ins_ndt_fdie::ins_test;
using ins::StateIndex;

TEST(ErrorStateEkfConstraintsTest, ZuptAndZihrHoldAStaticConsumerImu) {
  // A parked car with a noisy phone-grade IMU and no GNSS: the IMU detector finds the stop,
  // ZUPT holds the velocity and ZIHR the heading (gyro turn-on bias ~1 deg/s).
  const sim::StraightLineTrajectory parked(0.0, 130.0, {0.0, 0.0, 0.0}, 0.5, 0.01, -0.02, 0.0, 0.0);
  sim::ImuGeneratorParams imu_params;
  imu_params.errors = ins::consumerGradeMems();
  imu_params.seed = 5;
  sim::ImuGenerator generator(kDatum, imu_params);
  ins::InsGnssParams params;
  params.imu_grade = "consumer";
  params.stationarity.max_accel_std_mps2 = 0.1;
  params.stationarity.max_gyro_std_radps = 0.01;
  ins::InsGnssCore core(params);
  core.setDatum(kDatum);
  core.initializeFromReference(parked.at(0.0).navState());
  const double heading0 = ins::headingRad(core.insState().q_ned_from_frd);
  for (const ImuSample& s : generator.generate(parked, 0.01, 120.0)) core.processImu(s);
  int zupt = 0, zihr = 0;
  for (const ins::UpdateDecision& d : core.decisions()) {
    zupt += d.kind == ins::UpdateKind::kZupt && d.accepted;
    zihr += d.kind == ins::UpdateKind::kZihr && d.accepted;
  }
  EXPECT_GT(zupt, 1000);
  EXPECT_GT(zihr, 100);  // once per zihr_update_interval_s (1 s)
  EXPECT_TRUE(core.isStationary());
  const NavState nav = *core.navState();
  std::printf(
      "[ measured ] parked 120 s, consumer IMU: drift %.3f m, speed %.4f m/s, heading %.3f deg\n",
      (nav.position_enu_m - parked.at(120.0).position_enu_m).norm(), nav.velocity_enu_mps.norm(),
      (ins::headingRad(core.insState().q_ned_from_frd) - heading0) / kDegToRad);
  EXPECT_LT((nav.position_enu_m - parked.at(120.0).position_enu_m).norm(), 0.5);
  EXPECT_LT(nav.velocity_enu_mps.norm(), 0.05);
  EXPECT_LT(std::abs(ins::headingRad(core.insState().q_ned_from_frd) - heading0), 0.5 * kDegToRad);
}

/** Heading error (estimate - truth) [rad] and its sigma [rad] at the end of a parked stretch
 *  with a consumer IMU, started with a heading error drawn from the initial sigma. */
struct ParkedHeading {
  double error_rad = 0.0, sigma_rad = 0.0, initial_sigma_rad = 0.0;
  int zihr_updates = 0;
};

ParkedHeading parkedHeading(unsigned seed, bool use_zihr, double duration_s) {
  const sim::StraightLineTrajectory parked(0.0, duration_s + 10.0, {0.0, 0.0, 0.0}, 0.5, 0.01,
                                           -0.02, 0.0, 0.0);
  sim::ImuGeneratorParams imu_params;
  imu_params.errors = ins::consumerGradeMems();
  imu_params.seed = seed;
  sim::ImuGenerator generator(kDatum, imu_params);
  ins::InsGnssParams params;
  params.imu_grade = "consumer";
  params.use_zihr = use_zihr;
  params.stationarity.max_accel_std_mps2 = 0.1;
  params.stationarity.max_gyro_std_radps = 0.01;
  const NavState truth = parked.at(0.0).navState();
  ins::InsGnssCore true_start(params);
  true_start.setDatum(kDatum);
  true_start.initializeFromReference(truth);
  const double true_heading = ins::headingRad(true_start.insState().q_ned_from_frd);
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  NavState start = truth;
  start.attitude = Eigen::AngleAxisd(params.initial_heading_sigma_deg * kDegToRad * normal(rng),
                                     Eigen::Vector3d::UnitZ()) *
                   truth.attitude;
  ins::InsGnssCore core(params);
  core.setDatum(kDatum);
  core.initializeFromReference(start);
  ParkedHeading out;
  const int heading = StateIndex::kAttitude + 2;  // about NED down
  out.initial_sigma_rad = std::sqrt(core.covariance()(heading, heading));
  for (const ImuSample& s : generator.generate(parked, 0.01, duration_s)) core.processImu(s);
  const double e = ins::headingRad(core.insState().q_ned_from_frd) - true_heading;
  out.error_rad = std::atan2(std::sin(e), std::cos(e));
  out.sigma_rad = std::sqrt(core.covariance()(heading, heading));
  for (const ins::UpdateDecision& d : core.decisions())
    out.zihr_updates += d.kind == ins::UpdateKind::kZihr && d.accepted;
  return out;
}

TEST(ErrorStateEkfConstraintsTest, ZihrKeepsTheHeadingConsistentOverALongStop) {
  // Heading is not observable from a stop except, weakly, by gyrocompassing (the Earth rate
  // couples a heading error into the tilt, which ZUPT sees). ZIHR must stop the drift of a
  // consumer gyro (turn-on bias 1 deg/s) without pretending to know the heading: over 12
  // seeded 300 s stops started with a heading error drawn from the 5 deg prior, the heading
  // NEES stays inside its two-sided 95% bounds and the sigma above half its prior. The former
  // ZIHR, an absolute 0.1 deg heading measurement repeated at 10 Hz as if independent, drives
  // the sigma towards 0.1 deg / sqrt(updates), far below the real error.
  const int runs = 12;
  double nees_sum = 0.0;
  for (int seed = 1; seed <= runs; ++seed) {
    const ParkedHeading p = parkedHeading(static_cast<unsigned>(seed), true, 300.0);
    std::printf(
        "[ measured ] seed %d: heading error %.3f deg, sigma %.3f deg (initial %.3f), "
        "%d ZIHR updates\n",
        seed, p.error_rad / kDegToRad, p.sigma_rad / kDegToRad, p.initial_sigma_rad / kDegToRad,
        p.zihr_updates);
    EXPECT_GT(p.zihr_updates, 250);
    EXPECT_GT(p.sigma_rad, 0.5 * p.initial_sigma_rad);
    EXPECT_LT(std::abs(p.error_rad), 3.0 * p.sigma_rad);
    nees_sum += std::pow(p.error_rad / p.sigma_rad, 2);
  }
  const double mean_nees = nees_sum / runs;
  std::printf("[ measured ] heading NEES over %d stops: %.3f (95%% bounds %.3f..%.3f)\n", runs,
              mean_nees, ins::chi2Quantile(0.025, runs) / runs,
              ins::chi2Quantile(0.975, runs) / runs);
  EXPECT_GT(mean_nees, ins::chi2Quantile(0.025, runs) / runs);
  EXPECT_LT(mean_nees, ins::chi2Quantile(0.975, runs) / runs);

  // Without ZIHR the bias turns the heading and its sigma grows; with it, it does not.
  const ParkedHeading free = parkedHeading(1, false, 300.0);
  const ParkedHeading held = parkedHeading(1, true, 300.0);
  std::printf("[ measured ] seed 1 without ZIHR: heading error %.3f deg, sigma %.3f deg\n",
              free.error_rad / kDegToRad, free.sigma_rad / kDegToRad);
  EXPECT_GT(free.sigma_rad, 1.5 * free.initial_sigma_rad);
  EXPECT_LT(held.sigma_rad, free.initial_sigma_rad);
}

/** Max 2D error inside a GNSS outage for a consumer IMU with the given aids. */
double outageMax2dError_m(bool nhc, bool speed) {
  const sim::SplineTrajectory loop =
      sim::SplineTrajectory::rectangleLoop(0.0, 300.0, 150.0, 10.0, 2);
  sim::GnssGeneratorParams gnss_params = nominalGnss();
  gnss_params.outages.push_back({70.0, 20.0});
  sim::ImuGeneratorParams imu_params;
  imu_params.errors = ins::consumerGradeMems();
  imu_params.seed = 21;
  sim::ImuGenerator imu(kDatum, imu_params);
  sim::GnssGeneratorParams g = gnss_params;
  g.rate_hz = 5.0;
  sim::GnssGenerator gnss(kDatum, g);
  const std::vector<ImuSample> samples = imu.generate(loop, 0.0, 100.0);
  const std::vector<sim::GnssEpoch> epochs = gnss.generate(loop, 0.0, 100.0);
  ins::InsGnssParams params;
  params.imu_grade = "consumer";
  params.use_nhc = nhc;
  params.use_vehicle_speed = speed;
  ins::InsGnssCore core(params);
  core.setDatum(kDatum);
  core.initializeFromReference(loop.at(0.0).navState());
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  double max_error = 0.0;
  feedInOrder(core, samples, epochs, true, [&](const ImuSample& s) {
    const sim::TrajectorySample truth = loop.at(s.t);
    if (std::lround(s.t * 100.0) % 2 == 0) {  // 50 Hz CAN speed, 1 % scale error
      WheelSpeed w;
      w.t = s.t;
      w.speed_mps = 1.01 * truth.velocity_enu_mps.norm() + noise(rng);
      core.processWheelSpeed(w);
    }
    if (s.t > 70.0 && s.t < 90.0) {
      const Eigen::Vector3d e = core.navState()->position_enu_m - truth.position_enu_m;
      max_error = std::max(max_error, e.head<2>().norm());
    }
  });
  return max_error;
}

TEST(ErrorStateEkfConstraintsTest, NhcAndVehicleSpeedBoundTheOutageDrift) {
  const double ins_only = outageMax2dError_m(false, false);
  const double with_nhc = outageMax2dError_m(true, false);
  const double with_nhc_speed = outageMax2dError_m(true, true);
  std::printf(
      "[ measured ] consumer IMU, 20 s outage, max 2D error: INS %.2f m, +NHC %.2f m, "
      "+NHC+speed %.2f m\n",
      ins_only, with_nhc, with_nhc_speed);
  EXPECT_LT(with_nhc, ins_only);
  EXPECT_LT(with_nhc_speed, with_nhc);
  EXPECT_LT(with_nhc_speed, 3.0);
}

/** The IMU of a vehicle trajectory, mounted with rpy (tf-style, imu_link in base_link). */
class MountedImuTrajectory : public sim::KinematicTrajectory {
 public:
  MountedImuTrajectory(const sim::KinematicTrajectory& vehicle, const Eigen::Vector3d& rpy_rad)
      : vehicle_(vehicle),
        q_base_from_imu_(
            sim::quaternionFromYawPitchRollEnu(rpy_rad.z(), rpy_rad.y(), rpy_rad.x())) {}
  sim::TrajectorySample at(Time t) const override {
    sim::TrajectorySample s = vehicle_.at(t);
    s.q_enu_from_flu = s.q_enu_from_flu * q_base_from_imu_;
    s.angular_rate_flu_radps = q_base_from_imu_.conjugate() * s.angular_rate_flu_radps;
    return s;
  }
  Time startTime() const override { return vehicle_.startTime(); }
  Time endTime() const override { return vehicle_.endTime(); }

 private:
  const sim::KinematicTrajectory& vehicle_;
  Eigen::Quaterniond q_base_from_imu_;
};

/** The largest NHC lambda over 10 s (the first update, before the filter rotates away). */
double maxNhcLambda(const std::vector<double>& mounting_rpy_deg) {
  const sim::SplineTrajectory car =
      sim::SplineTrajectory::rectangleLoop(0.0, 300.0, 150.0, 10.0, 1);
  const MountedImuTrajectory imu(car, Eigen::Vector3d(1.0, -2.0, 4.0) * kDegToRad);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  ins::InsGnssParams params = tacticalParams();
  params.imu_mounting_rpy_deg = mounting_rpy_deg;
  params.initial_velocity_sigma_mps = 0.01;  // a well-known start: lambda ~ nu² / R
  params.initial_roll_pitch_sigma_deg = params.initial_heading_sigma_deg = 0.01;
  ins::InsGnssCore core(params);
  core.setDatum(kDatum);
  core.initializeFromReference(imu.at(20.0).navState());
  for (int k = 1; k <= 1000; ++k) core.processImu(generator.idealSample(imu.at(20.0 + k * 0.01)));
  double max_lambda = -1.0;
  for (const ins::UpdateDecision& d : core.decisions()) {
    if (d.kind == ins::UpdateKind::kNhc) max_lambda = std::max(max_lambda, d.lambda);
  }
  return max_lambda;
}

TEST(ErrorStateEkfConstraintsTest, NhcUsesTheImuMountingBoresight) {
  const double right = maxNhcLambda({1.0, -2.0, 4.0});
  const double wrong = maxNhcLambda({0.0, 0.0, 0.0});
  std::printf("[ measured ] max NHC lambda: correct boresight %.3g, none %.3g\n", right, wrong);
  EXPECT_GE(right, 0.0);
  EXPECT_LT(right, 1e-3);
  EXPECT_GT(wrong, 10.0);
}

/** Pitch and yaw [deg] of the boresight error left after a drive with a misaligned IMU. */
Eigen::Vector2d residualMisalignment_deg(double mounting_sigma_deg) {
  const sim::SplineTrajectory car =
      sim::SplineTrajectory::rectangleLoop(0.0, 300.0, 150.0, 10.0, 2);
  const Eigen::Vector3d true_rpy_deg(0.5, -2.0, 1.5);  // imu_link in base_link, unknown
  const MountedImuTrajectory mounted(car, true_rpy_deg * kDegToRad);
  sim::ImuGeneratorParams imu_params;  // tactical, every error on
  imu_params.seed = 5;
  sim::ImuGenerator imu(kDatum, imu_params);
  sim::GnssGenerator gnss(kDatum, nominalGnss());
  const std::vector<ImuSample> samples = imu.generate(mounted, 0.0, 300.0);
  const std::vector<sim::GnssEpoch> epochs = gnss.generate(mounted, 0.0, 300.0);
  ins::InsGnssParams params = tacticalParams();
  params.imu_mounting_sigma_deg = mounting_sigma_deg;
  ins::InsGnssCore core(params);
  core.setDatum(kDatum);
  core.initializeFromReference(mounted.at(0.0).navState());
  feedInOrder(core, samples, epochs, true);
  // Estimated vehicle <- IMU against the truth; roll is unobservable from NHC and not estimated.
  const Eigen::Matrix3d estimated = ins::vehicleFromImu(core.insState(), ins::VehicleMounting{});
  const Eigen::Matrix3d truth =
      ins::vehicleFromImuFrd({true_rpy_deg.x(), true_rpy_deg.y(), true_rpy_deg.z()});
  const Eigen::Vector3d residual =
      ins::rotationVectorFromQuaternion(Eigen::Quaterniond(truth * estimated.transpose()));
  return residual.tail<2>() / kDegToRad;
}

TEST(ErrorStateEkfConstraintsTest, NhcEstimatesTheImuMountingPitchAndYaw) {
  const Eigen::Vector2d fixed = residualMisalignment_deg(0.0);
  const Eigen::Vector2d estimated = residualMisalignment_deg(3.0);
  std::printf(
      "[ measured ] boresight error after 300 s (pitch, yaw deg): fixed %.3f %.3f, "
      "estimated %.3f %.3f\n",
      fixed.x(), fixed.y(), estimated.x(), estimated.y());
  EXPECT_NEAR(std::abs(fixed.x()), 2.0, 0.1);  // nothing estimated: the whole misalignment
  EXPECT_NEAR(std::abs(fixed.y()), 1.5, 0.1);
  EXPECT_LT(estimated.cwiseAbs().maxCoeff(), 0.1);
}

}  // namespace
}  // namespace ins_ndt_fdie
