/** @brief Tests of the alignment, the stationarity detector and the GNSS noise-scale learning. */
#include "ins_filter_test_support.h"

#include <error_state_ekf.h>
#include <frame_boundary.h>
#include <gnss_generator.h>
#include <imu_generator.h>
#include <ins_gnss_core.h>
#include <kinematic_trajectory.h>
#include <measurement_models.h>
#include <noise_scale_estimator.h>
#include <stationarity_detector.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace ins_ndt_fdie {
namespace {

using namespace ins_ndt_fdie::ins_test;

TEST(ErrorStateEkfAlignmentTest, LevelsWhenStaticThenTakesHeadingFromGnssCourse) {
  const Eigen::Vector3d start(0.0, 0.0, 0.0);
  const double yaw = 0.9, pitch = -0.02, roll = 0.03;
  const sim::StraightLineTrajectory still(0.0, 5.0, start, yaw, pitch, roll, 0.0, 0.0);
  const sim::StraightLineTrajectory moving(5.0, 20.0, start, yaw, pitch, roll, 0.0, 1.0);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  sim::GnssGeneratorParams gnss_params;
  gnss_params.white_sigma_horizontal_m = gnss_params.white_sigma_vertical_m = 0.0;
  gnss_params.velocity_white_sigma_mps = 0.0;
  sim::GnssGenerator gnss(kDatum, gnss_params);
  ins::InsGnssCore core(tacticalParams());
  core.setDatum(kDatum);
  std::vector<sim::GnssEpoch> epochs = gnss.generate(still, 0.0, 4.95);
  const std::vector<sim::GnssEpoch> moving_epochs = gnss.generate(moving, 5.0, 20.0);
  epochs.insert(epochs.end(), moving_epochs.begin(), moving_epochs.end());
  std::vector<ImuSample> imu;
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * 0.01;
    imu.push_back(generator.idealSample(t < 5.0 ? still.at(t) : moving.at(t)));
  }
  feedInOrder(core, imu, epochs, true);
  ASSERT_TRUE(core.isInitialized());
  const std::optional<NavState> nav = core.navState();
  ASSERT_TRUE(nav.has_value());
  const sim::TrajectorySample truth = moving.at(nav->t);
  EXPECT_LT(nav->attitude.angularDistance(truth.q_enu_from_flu), 0.2 * kDegToRad);
  EXPECT_LT((nav->position_enu_m - truth.position_enu_m).norm(), 0.5);
}

TEST(NoiseScaleEstimatorTest, RecoversTheOverconfidenceFactorDespiteOutliers) {
  // Innovations of a receiver whose real covariance is 100 x the reported one (10 x sigma),
  // with 40 % gross outliers: the median matching finds s with H P H^T + s R consistent.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  const double true_scale = 100.0;
  ins::Measurement::Noise r = Eigen::Vector3d(0.01, 0.01, 0.04).asDiagonal();
  ins::Measurement::Noise hpht = Eigen::Matrix3d::Identity() * 0.05;
  ins::NoiseScaleParams params;
  params.window_epochs = 200;
  ins::NoiseScaleEstimator estimator(params);
  EXPECT_EQ(estimator.scale(), 1.0);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Matrix3d s = hpht + true_scale * r;
    Eigen::Vector3d nu = s.llt().matrixL() * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    if (k % 5 < 2) nu += Eigen::Vector3d(30.0, -20.0, 50.0);  // NLOS jumps
    ins::Measurement::Vector innovation = nu;
    estimator.add(innovation, hpht, r);
    if (k == 3) {
      EXPECT_EQ(estimator.scale(), 1.0);  // fewer than min_epochs
    }
  }
  std::printf("[ measured ] noise scale with 40 %% outliers: %.1f (true %.0f)\n", estimator.scale(),
              true_scale);
  // The outliers shift the median up (60 % inliers: the 5/6 quantile of the inliers).
  EXPECT_GT(estimator.scale(), 0.7 * true_scale);
  EXPECT_LT(estimator.scale(), 2.5 * true_scale);
  // Consistent innovations: never below the reported covariance.
  ins::NoiseScaleEstimator honest(params);
  for (int k = 0; k < 50; ++k) {
    ins::Measurement::Vector innovation =
        Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * 0.01;
    honest.add(innovation, hpht, r);
  }
  EXPECT_EQ(honest.scale(), 1.0);
}

TEST(StationarityTest, GnssSpeedVetoesTheImuDetector) {
  ins::StationarityParams params;
  ins::StationarityDetector detector(params);
  for (int k = 0; k <= 100; ++k) {  // a perfectly quiet IMU (no vibration) for 1 s
    ins::ImuRatesFrd raw;
    raw.t = k * 0.01;
    raw.specific_force_frd_mps2 = Eigen::Vector3d(0.0, 0.0, -9.8);
    detector.addImu(raw);
  }
  const Eigen::Vector3d no_bias = Eigen::Vector3d::Zero();
  EXPECT_TRUE(detector.isStationary(1.0, no_bias));
  detector.addGnssSpeed(0.5, 1.2);  // the receiver says 1.2 m/s
  EXPECT_FALSE(detector.isStationary(1.0, no_bias));
  detector.addGnssSpeed(0.6, 0.1);  // creeping below the threshold: the IMU decides
  EXPECT_TRUE(detector.isStationary(1.0, no_bias));
  detector.addGnssSpeed(0.7, 1.2);
  EXPECT_TRUE(detector.isStationary(0.7 + params.gnss_speed_timeout_s + 0.1, no_bias));  // stale
}

TEST(StationarityTest, SmoothBrakingIsNotAStop) {
  // A vibration-free IMU braking at 0.5 m/s² from 1 m/s: variance alone calls it a stop; the
  // levelled mean specific force (0.5 m/s² horizontal) does not. Then parked: a stop.
  const sim::StraightLineTrajectory braking(0.0, 1.9, {0.0, 0.0, 0.0}, 0.4, 0.0, 0.0, 1.0, -0.5);
  const sim::StraightLineTrajectory parked(1.9, 5.0, braking.at(1.9).position_enu_m, 0.4, 0.0, 0.0,
                                           0.0, 0.0);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  ins::InsGnssParams params = tacticalParams();
  params.zupt_max_filter_speed_mps = 2.0;  // only the acceleration test can refuse
  // A filter levelled to 0.05 deg (as after a drive): the allowance is 0.15 + 3 (bias + g tilt)
  // sigma = 0.19 m/s² (with the default 2 deg it is 1.2 m/s²: no test before convergence).
  params.initial_roll_pitch_sigma_deg = 0.05;
  ins::InsGnssCore core(params);
  core.setDatum(kDatum);
  core.initializeFromReference(braking.at(0.0).navState());
  int stationary_while_braking = 0, stationary_parked = 0;
  for (int k = 1; k <= 500; ++k) {
    const double t = k * 0.01;
    core.processImu(generator.idealSample(t < 1.9 ? braking.at(t) : parked.at(t)));
    if (t > 0.6 && t < 1.8) stationary_while_braking += core.isStationary();
    if (t > 3.0) stationary_parked += core.isStationary();
  }
  EXPECT_EQ(stationary_while_braking, 0);
  EXPECT_GT(stationary_parked, 190);
}

TEST(ErrorStateEkfNoiseScaleTest, EachFixStatusLearnsItsOwnScale) {
  // A receiver whose driver reports a nominal error per fix type (as nmea_navsat_driver:
  // 0.1 m x HDOP for DGPS, 4 m x HDOP for a single-point fix): SBAS fixes report 5 cm but
  // scatter 1.5 m, single-point fixes report their real 1.5 m. Every other 20 s block is
  // single-point. One scale learnt from both collapses to ~1 after each single-point block
  // (their NIS is consistent at scale 1), and the next SBAS fixes are fused with 5 cm.
  const sim::SplineTrajectory loop =
      sim::SplineTrajectory::rectangleLoop(0.0, 300.0, 150.0, 10.0, 2);
  sim::GnssGeneratorParams gnss = nominalGnss();
  gnss.white_sigma_horizontal_m = 1.5;
  gnss.white_sigma_vertical_m = 3.0;
  gnss.reported_sigma_horizontal_m = 0.05;
  gnss.reported_sigma_vertical_m = 0.1;
  gnss.status = GnssFixStatus::kSbas;
  SimulatedDrive drive = simulateLoop(175.0, 21, 1.0, gnss, loop);  // two laps: 180 s
  const auto single_point = [](Time t) { return std::fmod(t, 40.0) >= 20.0; };
  for (sim::GnssEpoch& e : drive.gnss) {
    if (!single_point(e.fix.t)) continue;
    e.fix.status = GnssFixStatus::kSingle;
    e.fix.covariance_enu_m2 = Eigen::Vector3d(2.25, 2.25, 9.0).asDiagonal();
  }
  ins::InsGnssParams params = tacticalParams();
  params.gnss_noise_scale_adaptive = true;
  params.gnss_position_test = "horizontal_vertical";
  ins::InsGnssCore core(params);
  core.setDatum(kDatum);
  core.initializeFromReference(loop.at(0.0).navState());
  feedInOrder(core, drive.imu, drive.gnss, true);
  double min_sbas_scale = INFINITY, max_single_scale = 0.0;
  int sbas = 0, single = 0;
  for (const ins::UpdateDecision& d : core.decisions()) {
    if (d.kind != ins::UpdateKind::kGnssHorizontal || d.t < 60.0) continue;
    if (single_point(d.t)) {
      max_single_scale = std::max(max_single_scale, d.noise_scale);
      ++single;
    } else {
      min_sbas_scale = std::min(min_sbas_scale, d.noise_scale);
      ++sbas;
    }
  }
  std::printf(
      "[ measured ] noise scale after 60 s: SBAS min %.1f (%d fixes, (1.5/0.05)^2 = 900), "
      "single-point max %.2f (%d fixes)\n",
      min_sbas_scale, sbas, max_single_scale, single);
  EXPECT_GT(sbas, 50);
  EXPECT_GT(single, 50);
  EXPECT_GT(min_sbas_scale, 200.0);
  EXPECT_LT(max_single_scale, 4.0);
}

/** A 20 s NLOS street (every fix 15 m east) after 60 s of good fixes, per learn_from. */
class NoiseScaleLearnFromTest : public ::testing::TestWithParam<std::string> {};

TEST_P(NoiseScaleLearnFromTest, ARunOfNlosFixesIsAdmittedOnlyWhenEveryInnovationIsLearnt) {
  const sim::SplineTrajectory loop =
      sim::SplineTrajectory::rectangleLoop(0.0, 300.0, 150.0, 10.0, 2);
  SimulatedDrive drive = simulateLoop(85.0, 5, 10.0, nominalGnss(), loop);
  const auto nlos = [](Time t) { return t >= 60.0 && t < 80.0; };
  for (sim::GnssEpoch& e : drive.gnss)
    if (nlos(e.fix.t))
      e.fix.longitude_deg += 15.0 / (111.32e3 * std::cos(kDatum.latitude_deg * M_PI / 180.0));
  ins::InsGnssParams params = tacticalParams();
  params.gnss_noise_scale_adaptive = true;
  params.gnss_position_test = "horizontal_vertical";
  params.gnss_noise_scale.learn_from = GetParam();
  params.gate.lockout_min_duration_s = 60.0;  // the estimator alone decides (no guard)
  ins::InsGnssCore core(params);
  core.setDatum(kDatum);
  core.initializeFromReference(loop.at(0.0).navState());
  double max_error_m = 0.0;
  feedInOrder(core, drive.imu, drive.gnss, true, [&](const ImuSample& sample) {
    if (sample.t < 60.0 || sample.t >= 80.0 || std::fmod(sample.t, 1.0) > 0.005) return;
    const std::optional<NavState> nav = core.navState();
    if (!nav) return;
    const Eigen::Vector3d error = nav->position_enu_m - loop.at(nav->t).position_enu_m;
    max_error_m = std::max(max_error_m, error.head<2>().norm());
  });
  int nlos_accepted = 0;
  for (const ins::UpdateDecision& d : core.decisions())
    if (d.kind == ins::UpdateKind::kGnssHorizontal && nlos(d.t) && d.accepted) ++nlos_accepted;
  std::printf("[ measured ] learn_from %s: %d of 200 NLOS fixes fused, largest 2D error %.2f m\n",
              GetParam().c_str(), nlos_accepted, max_error_m);
  if (GetParam() == "gate_passed") {
    EXPECT_EQ(nlos_accepted, 0);
    EXPECT_LT(max_error_m, 1.0);
  } else {  // the median over 3 s of NLOS innovations makes R as large as the jump
    EXPECT_GT(nlos_accepted, 100);
  }
}

INSTANTIATE_TEST_SUITE_P(LearnFrom, NoiseScaleLearnFromTest,
                         ::testing::Values("all", "gate_passed"));

}  // namespace
}  // namespace ins_ndt_fdie
