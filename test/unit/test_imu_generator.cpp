/** @brief Unit tests of the simulator IMU and GNSS generators the filter tests run on. */
#include "ins_filter_test_support.h"

#include <frame_boundary.h>
#include <gnss_generator.h>
#include <imu_generator.h>
#include <ins_ndt_fdie/earth_model.h>
#include <ins_ndt_fdie/imu_grades.h>
#include <kinematic_trajectory.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ins_ndt_fdie {
namespace {

using namespace ins_ndt_fdie::ins_test;

TEST(ImuGeneratorTest, LevelStaticImuReadsGravityAndEarthRate) {
  // Level, x forward pointing north: FLU reads +g up and the Earth rate on x (north) and z (up).
  const sim::StraightLineTrajectory still(0.0, 1.0, {0.0, 0.0, 0.0}, M_PI / 2, 0.0, 0.0, 0.0, 0.0);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  const ImuSample s = generator.idealSample(still.at(0.5));
  const double lat = kDatum.latitude_deg * kDegToRad;
  const double g = ins::normalGravity_mps2(lat, kDatum.height_m);
  EXPECT_NEAR(s.specific_force_mps2.x(), 0.0, 1e-9);
  EXPECT_NEAR(s.specific_force_mps2.y(), 0.0, 1e-9);
  EXPECT_NEAR(s.specific_force_mps2.z(), g, 1e-9);
  EXPECT_NEAR(s.angular_rate_radps.x(), ins::kEarthRotationRate_radps * std::cos(lat), 1e-12);
  EXPECT_NEAR(s.angular_rate_radps.y(), 0.0, 1e-12);
  EXPECT_NEAR(s.angular_rate_radps.z(), ins::kEarthRotationRate_radps * std::sin(lat), 1e-12);
}

TEST(ImuGeneratorTest, WhiteNoiseMatchesGradeAndSeedReproduces) {
  const sim::StraightLineTrajectory still(0.0, 100.0, {0.0, 0.0, 0.0}, 0.0, 0.0, 0.0, 0.0, 0.0);
  sim::ImuGeneratorParams params = sim::ImuGeneratorParams::noiseFree(100.0);
  params.white_noise = true;
  params.errors = ins::consumerGradeMems();
  params.seed = 42;
  sim::ImuGenerator a(kDatum, params), b(kDatum, params);
  const sim::ImuGenerator ideal(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  const std::vector<ImuSample> sa = a.generate(still, 0.0, 99.99);
  const std::vector<ImuSample> sb = b.generate(still, 0.0, 99.99);
  ASSERT_EQ(sa.size(), 10000u);
  double accel_sq = 0.0, gyro_sq = 0.0;
  for (size_t k = 0; k < sa.size(); ++k) {
    EXPECT_EQ(sa[k].specific_force_mps2, sb[k].specific_force_mps2);
    const ImuSample truth = ideal.idealSample(still.at(sa[k].t));
    accel_sq += (sa[k].specific_force_mps2 - truth.specific_force_mps2).squaredNorm() / 3.0;
    gyro_sq += (sa[k].angular_rate_radps - truth.angular_rate_radps).squaredNorm() / 3.0;
  }
  const ins::ImuErrorSigmasSi si = ins::toSi(params.errors);
  EXPECT_NEAR(std::sqrt(accel_sq / sa.size()), si.accel_noise_density_mps2_per_sqrt_hz * 10.0,
              0.03 * si.accel_noise_density_mps2_per_sqrt_hz * 10.0);
  EXPECT_NEAR(std::sqrt(gyro_sq / sa.size()), si.gyro_noise_density_radps_per_sqrt_hz * 10.0,
              0.03 * si.gyro_noise_density_radps_per_sqrt_hz * 10.0);
}

TEST(ImuGeneratorTest, TacticalPresetIsTheTable2PwrPak7) {
  const ins::ImuErrorSigmasSi si = ins::toSi(ins::tacticalGradePwrPak7());
  EXPECT_NEAR(si.accel_bias_instability_mps2, 0.012e-3 * 9.80665, 1e-12);
  EXPECT_NEAR(si.gyro_bias_instability_radps, 0.8 * M_PI / 180.0 / 3600.0, 1e-15);
  EXPECT_NEAR(si.accel_noise_density_mps2_per_sqrt_hz, 0.025 / 60.0, 1e-15);
  EXPECT_NEAR(si.gyro_noise_density_radps_per_sqrt_hz, 0.06 * M_PI / 180.0 / 60.0, 1e-15);
}

TEST(ImuGeneratorTest, SplineDerivativesAreConsistentAndSmooth) {
  const sim::SplineTrajectory loop =
      sim::SplineTrajectory::rectangleLoop(0.0, 300.0, 150.0, 10.0, 1);
  const double h = 1e-4;
  for (double t = 1.0; t < loop.endTime() - 1.0; t += 0.37) {
    const sim::TrajectorySample s = loop.at(t), p = loop.at(t + h), m = loop.at(t - h);
    EXPECT_LT(((p.position_enu_m - m.position_enu_m) / (2 * h) - s.velocity_enu_mps).norm(), 1e-6);
    EXPECT_LT(
        ((p.velocity_enu_mps - m.velocity_enu_mps) / (2 * h) - s.acceleration_enu_mps2).norm(),
        1e-5);
    const Eigen::Vector3d rotation =
        ins::rotationVectorFromQuaternion(m.q_enu_from_flu.conjugate() * p.q_enu_from_flu);
    EXPECT_LT((rotation / (2 * h) - s.angular_rate_flu_radps).norm(), 1e-6);
    EXPECT_GT(s.velocity_enu_mps.norm(), 5.0);
  }
  // Across a knot (every 2 s) acceleration is continuous.
  const sim::TrajectorySample before = loop.at(20.0 - 1e-7), after = loop.at(20.0 + 1e-7);
  EXPECT_LT((before.acceleration_enu_mps2 - after.acceleration_enu_mps2).norm(), 1e-5);
}

TEST(ImuGeneratorGnssTest, OutagesNlosAndReportedCovariance) {
  const sim::StraightLineTrajectory line(0.0, 100.0, {0.0, 0.0, 0.0}, 0.0, 0.0, 0.0, 10.0, 0.0);
  sim::GnssGeneratorParams params;
  params.rate_hz = 10.0;
  params.white_sigma_horizontal_m = 0.3;
  params.multipath_sigma_horizontal_m = 1.0;
  params.multipath_time_constant_s = 20.0;
  params.reported_sigma_horizontal_m = 0.3;  // overconfident: multipath is not reported
  params.outages.push_back({20.0, 10.0});
  params.scheduled_nlos.push_back({{50.0, 5.0}, Eigen::Vector3d(30.0, 0.0, 10.0)});
  sim::GnssGenerator generator(kDatum, params);
  const std::vector<sim::GnssEpoch> epochs = generator.generate(line, 0.0, 99.95);
  EXPECT_EQ(epochs.size(), 900u);
  const ins::MapFrame map(kDatum);
  int nlos = 0;
  for (const sim::GnssEpoch& e : epochs) {
    EXPECT_FALSE(e.fix.t >= 20.0 && e.fix.t < 30.0);
    EXPECT_NEAR(std::sqrt(e.fix.covariance_enu_m2(0, 0)), 0.3, 1e-12);
    const ins::GeodeticRad g =
        ins::geodeticRadFromDeg(e.fix.latitude_deg, e.fix.longitude_deg, e.fix.height_m);
    InsState at;
    at.latitude_rad = g.latitude_rad;
    at.longitude_rad = g.longitude_rad;
    at.height_m = g.height_m;
    EXPECT_LT((map.positionEnu(at) - e.true_antenna_enu_m - e.position_error_enu_m).norm(), 1e-6);
    if (e.nlos) {
      ++nlos;
      EXPECT_GT(e.position_error_enu_m.x(), 20.0);
    }
  }
  EXPECT_EQ(nlos, 50);
}

}  // namespace
}  // namespace ins_ndt_fdie
