/** @brief Unit tests of the strapdown mechanization, the normal gravity and the frame boundary. */
#include "ins_filter_test_support.h"
#include "test_paths.h"

#include <frame_boundary.h>
#include <imu_generator.h>
#include <initial_alignment.h>
#include <ins_ndt_fdie/earth_model.h>
#include <kinematic_trajectory.h>
#include <reference_trajectory.h>
#include <strapdown.h>

#include <gtest/gtest.h>
#include <GeographicLib/NormalGravity.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace ins_ndt_fdie {
namespace {

using namespace ins_ndt_fdie::ins_test;
using ins::CovarianceMatrix;

InsState truthState(const ins::MapFrame& map, const sim::TrajectorySample& truth) {
  return map.fromNavState(truth.navState(), InsState{});
}

/** Integrates the generator's noise-free IMU from the true state; returns the largest error. */
double noiseFreeDrift_m(const sim::KinematicTrajectory& trajectory, double rate_hz,
                        double duration_s, bool quadratic = false) {
  const ins::MapFrame map(kDatum);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(rate_hz));
  const Time t0 = trajectory.startTime();
  InsState state = truthState(map, trajectory.at(t0));
  ins::ImuSampleInterpolator samples;
  samples.quadratic = quadratic;
  samples.push(ins::imuRatesFromSample(generator.idealSample(trajectory.at(t0))));
  double max_error_m = 0.0;
  const long count = std::lround(duration_s * rate_hz);
  for (long k = 1; k <= count; ++k) {
    const sim::TrajectorySample truth = trajectory.at(t0 + k / rate_hz);
    samples.push(ins::imuRatesFromSample(generator.idealSample(truth)));
    ins::strapdownStep(samples.step(state.t, truth.t), state);
    max_error_m = std::max(max_error_m, (map.positionEnu(state) - truth.position_enu_m).norm());
  }
  return max_error_m;
}

// Strapdown mechanization

TEST(StrapdownTest, NormalGravityMatchesGeographicLib) {
  const GeographicLib::NormalGravity& wgs84 = GeographicLib::NormalGravity::WGS84();
  for (double lat_deg : {0.0, 22.3, 37.7, 60.0, 85.0}) {
    for (double h : {0.0, 100.0, 1000.0}) {
      double g_north = 0.0, g_up = 0.0;
      wgs84.Gravity(lat_deg, h, g_north, g_up);
      EXPECT_NEAR(ins::normalGravity_mps2(lat_deg * kDegToRad, h), std::hypot(g_north, g_up), 2e-6)
          << lat_deg << " deg, " << h << " m";
    }
  }
}

TEST(StrapdownTest, StaticStaysPutOver60And600Seconds) {
  const sim::StraightLineTrajectory still(0.0, 700.0, {5.0, -3.0, 1.0}, 0.3, 0.05, -0.03, 0.0, 0.0);
  const double drift_60_m = noiseFreeDrift_m(still, 100.0, 60.0);
  const double drift_600_m = noiseFreeDrift_m(still, 100.0, 600.0);
  std::printf("[ measured ] static noise-free drift: 60 s %.3e m, 600 s %.3e m\n", drift_60_m,
              drift_600_m);
  EXPECT_LT(drift_60_m, 1e-3);
  EXPECT_LT(drift_600_m, 1e-2);
}

TEST(StrapdownTest, StraightLineWithin1cmOver60Seconds) {
  const sim::StraightLineTrajectory line(0.0, 100.0, {0.0, 0.0, 0.0}, 0.7, -0.02, 0.01, 15.0, 0.3);
  const double drift_m = noiseFreeDrift_m(line, 100.0, 60.0);
  std::printf("[ measured ] straight line noise-free drift 60 s: %.3e m\n", drift_m);
  EXPECT_LT(drift_m, 0.01);
}

TEST(StrapdownTest, ConstantRateTurnWithin1cmOver60Seconds) {
  const sim::ConstantRateTurnTrajectory turn(0.0, 100.0, {0.0, 0.0, 0.0}, 50.0, 10.0, 0.0, true);
  const double linear_m = noiseFreeDrift_m(turn, 100.0, 60.0);
  const double quadratic_m = noiseFreeDrift_m(turn, 100.0, 60.0, true);
  std::printf("[ measured ] turn noise-free drift 60 s: linear %.3e m, quadratic %.3e m\n",
              linear_m, quadratic_m);
  EXPECT_LT(linear_m, 0.01);
  EXPECT_LT(quadratic_m, 0.01);
}

TEST(StrapdownTest, TurnAndSplineLoopWithinHalfMetreOver600Seconds) {
  const sim::ConstantRateTurnTrajectory turn(0.0, 700.0, {0.0, 0.0, 0.0}, 50.0, 10.0, 0.0, false);
  const sim::SplineTrajectory loop =
      sim::SplineTrajectory::rectangleLoop(0.0, 400.0, 200.0, 12.0, 8);
  const double turn_m = noiseFreeDrift_m(turn, 100.0, 600.0);
  const double loop_60_m = noiseFreeDrift_m(loop, 100.0, 60.0);
  const double loop_600_m = noiseFreeDrift_m(loop, 100.0, 600.0);
  std::printf(
      "[ measured ] noise-free drift 600 s: turn %.3e m; spline loop 60 s %.3e m, 600 s %.3e m\n",
      turn_m, loop_60_m, loop_600_m);
  EXPECT_LT(turn_m, 0.5);
  EXPECT_LT(loop_60_m, 0.01);
  EXPECT_LT(loop_600_m, 0.5);
}

TEST(StrapdownTest, ReferenceTrajectoryOfARealDriveWithin1cmOver60Seconds) {
  // The UrbanNav SPAN-CPT epochs (1 Hz, stops, turns, real roll/pitch) through cubic splines:
  // the IMU generated from them integrates back onto the splined trajectory. Cubic splines are
  // C2 only: their jerk steps at every knot, which the linear interpolation of the rates
  // between samples turns into a slow drift (0.6 m over 600 s, far below the fixes' errors).
  const std::string path = test::sharedDataDir() + "/real/urbannav_hk_tst/reference.csv";
  if (!test::exists(path)) GTEST_SKIP() << "shared data absent: " << path;
  const Trajectory epochs = readTrajectoryCsv(path);
  const sim::ReferenceTrajectory drive(epochs, Datum::fromOrigin(epochs.front().position));
  const double drift_60_m = noiseFreeDrift_m(drive, 100.0, 60.0);
  const double drift_600_m = noiseFreeDrift_m(drive, 100.0, 600.0);
  std::printf("[ measured ] UrbanNav reference noise-free drift: 60 s %.3e m, 600 s %.3e m\n",
              drift_60_m, drift_600_m);
  EXPECT_LT(drift_60_m, 0.01);
  EXPECT_LT(drift_600_m, 1.0);
}

TEST(StrapdownTest, LevelingRecoversRollAndPitch) {
  const ins::MapFrame map(kDatum);
  const sim::StraightLineTrajectory still(0.0, 10.0, {0.0, 0.0, 0.0}, 1.1, 0.04, -0.06, 0.0, 0.0);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  const ins::ImuRatesFrd raw = ins::imuRatesFromSample(generator.idealSample(still.at(1.0)));
  const ins::RollPitch level = ins::levelingFromSpecificForce(raw.specific_force_frd_mps2);
  const InsState truth = truthState(map, still.at(1.0));
  const Eigen::Matrix3d c = truth.q_ned_from_frd.toRotationMatrix();
  EXPECT_NEAR(level.roll_rad, std::atan2(c(2, 1), c(2, 2)), 1e-9);
  EXPECT_NEAR(level.pitch_rad, -std::asin(c(2, 0)), 1e-9);
}

TEST(StrapdownTest, FrameBoundaryRoundTrips) {
  const ins::MapFrame map(kDatum);
  NavState nav;
  nav.t = 3.0;
  nav.position_enu_m = Eigen::Vector3d(1500.0, -800.0, 12.0);
  nav.velocity_enu_mps = Eigen::Vector3d(3.0, 9.0, -0.3);
  nav.attitude = sim::quaternionFromYawPitchRollEnu(0.4, -0.05, 0.02);
  const InsState s = map.fromNavState(nav, InsState{});
  const NavState back = map.toNavState(s, CovarianceMatrix::Identity());
  EXPECT_LT((back.position_enu_m - nav.position_enu_m).norm(), 1e-6);
  EXPECT_LT((back.velocity_enu_mps - nav.velocity_enu_mps).norm(), 1e-9);
  EXPECT_LT(back.attitude.angularDistance(nav.attitude), 1e-9);
  // Level, facing north in ENU/FLU = heading 0 in NED/FRD.
  const Eigen::Quaterniond north_enu = sim::quaternionFromYawPitchRollEnu(M_PI / 2, 0.0, 0.0);
  EXPECT_LT(ins::nedFrdFromEnuFlu(north_enu).angularDistance(Eigen::Quaterniond::Identity()),
            1e-12);
  EXPECT_LT(
      ins::enuFluFromNedFrd(ins::nedFrdFromEnuFlu(nav.attitude)).angularDistance(nav.attitude),
      1e-12);
}

}  // namespace
}  // namespace ins_ndt_fdie
