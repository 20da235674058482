/** @brief Unit tests of the INS/GNSS filter: mechanization, Jacobians, gate, RTS, bad input. */
#include <chi2.h>
#include <ins_ndt_fdie/earth_model.h>
#include <error_dynamics.h>
#include <error_state_ekf.h>
#include <frame_boundary.h>
#include <ins_ndt_fdie/imu_grades.h>
#include <initial_alignment.h>
#include <ins_gnss_core.h>
#include <measurement_models.h>
#include <noise_scale_estimator.h>
#include <rts_smoother.h>
#include <stationarity_detector.h>
#include <strapdown.h>
#include <gnss_generator.h>
#include <imu_generator.h>
#include <kinematic_trajectory.h>
#include <reference_trajectory.h>
#include "test_paths.h"

#include <gtest/gtest.h>
#include <GeographicLib/NormalGravity.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <string>

namespace ins_ndt_fdie {
namespace {

using ins::CovarianceMatrix;
using ins::ErrorVector;
using ins::InsState;
using ins::kDegToRad;
using ins::kStateCount;
using ins::StateIndex;

const Geodetic kDatum{37.7210, -122.4723, 31.6};

// ------------------------------------------------------------------------------------------
// Helpers
// ------------------------------------------------------------------------------------------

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

/** A generic nominal state away from every singular or trivial configuration. */
InsState genericState() {
  InsState s;
  s.t = 100.0;
  s.latitude_rad = 37.0 * kDegToRad;
  s.longitude_rad = -122.0 * kDegToRad;
  s.height_m = 45.0;
  s.velocity_ned_mps = Eigen::Vector3d(10.0, -3.0, 0.2);
  s.q_ned_from_frd =
      ins::quaternionFromEulerNed(3.0 * kDegToRad, -2.0 * kDegToRad, 40.0 * kDegToRad);
  s.imu_errors.accel_bias_frd_mps2 = Eigen::Vector3d(0.01, -0.02, 0.005);
  s.imu_errors.gyro_bias_frd_radps = Eigen::Vector3d(1e-4, -2e-4, 5e-5);
  s.imu_errors.accel_scale = Eigen::Vector3d(1e-4, -2e-4, 3e-4);
  s.imu_errors.gyro_scale = Eigen::Vector3d(-1e-4, 2e-4, 1e-4);
  s.vehicle_speed_scale = 0.01;
  s.q_mounting_correction = ins::quaternionFromRotationVector(Eigen::Vector3d(0.0, 0.02, -0.03));
  return s;
}

ins::ImuRatesFrd genericRawRates() {
  ins::ImuRatesFrd raw;
  raw.t = 100.0;
  raw.specific_force_frd_mps2 = Eigen::Vector3d(0.8, -0.4, -9.7);
  raw.angular_rate_frd_radps = Eigen::Vector3d(0.05, -0.02, 0.3);
  return raw;
}

/** Scale of the perturbation of each error-state element for numeric differentiation. */
double perturbationScale(int index) {
  if (index < StateIndex::kVelocity) return 1e-2;
  if (index < StateIndex::kAttitude) return 1e-3;
  if (index < StateIndex::kAccelBias) return 1e-6;
  if (index < StateIndex::kGyroBias) return 1e-4;
  if (index < StateIndex::kAccelScale) return 1e-6;
  return 1e-5;
}

/** H = d nu(x (+) dx) / d dx * (-1), by central differences. */
Eigen::MatrixXd numericJacobian(const InsState& x,
                                const std::function<ins::Measurement(const InsState&)>& model) {
  const int dim = model(x).dim();
  Eigen::MatrixXd h(dim, kStateCount);
  for (int j = 0; j < kStateCount; ++j) {
    const double eps = perturbationScale(j);
    ErrorVector dx = ErrorVector::Zero();
    dx(j) = eps;
    InsState plus = x, minus = x;
    ins::injectErrorState(dx, plus);
    ins::injectErrorState(-dx, minus);
    Eigen::VectorXd nu_plus = model(plus).innovation, nu_minus = model(minus).innovation;
    h.col(j) = -(nu_plus - nu_minus) / (2.0 * eps);
  }
  return h;
}

void expectJacobianMatchesNumeric(const std::function<ins::Measurement(const InsState&)>& model) {
  const InsState x = genericState();
  const ins::Measurement m = model(x);
  const Eigen::MatrixXd numeric = numericJacobian(x, model);
  const Eigen::MatrixXd analytic = m.jacobian;
  ASSERT_EQ(numeric.rows(), analytic.rows());
  const double scale = std::max(1.0, analytic.cwiseAbs().maxCoeff());
  for (int r = 0; r < analytic.rows(); ++r) {
    for (int c = 0; c < kStateCount; ++c) {
      EXPECT_NEAR(analytic(r, c), numeric(r, c), 2e-5 * scale + 2e-3 * std::abs(numeric(r, c)))
          << ins::toString(m.kind) << " row " << r << " col " << c;
    }
  }
}

ins::VehicleMounting genericMounting() {
  ins::VehicleMounting mounting;
  mounting.c_vehicle_from_imu = ins::vehicleFromImuFrd({1.0, -0.5, 2.0});
  mounting.lever_arm_imu_to_constraint_point_frd_m = Eigen::Vector3d(-1.5, 0.2, 0.4);
  return mounting;
}

ins::InsGnssParams tacticalParams() {
  ins::InsGnssParams params;
  params.imu_grade = "tactical";
  return params;
}

/** IMU samples and GNSS epochs delivered in time order (GNSS first on equal stamps). */
void feedInOrder(ins::InsGnssCore& core, const std::vector<ImuSample>& imu,
                 const std::vector<sim::GnssEpoch>& gnss, bool with_velocity,
                 const std::function<void(const ImuSample&)>& after_imu = nullptr) {
  size_t g = 0;
  for (const ImuSample& sample : imu) {
    while (g < gnss.size() && gnss[g].fix.t <= sample.t) {
      core.processGnssFix(gnss[g].fix);
      if (with_velocity) core.processGnssVelocity(gnss[g].velocity);
      ++g;
    }
    core.processImu(sample);
    if (after_imu) after_imu(sample);
  }
}

// ------------------------------------------------------------------------------------------
// Strapdown mechanization
// ------------------------------------------------------------------------------------------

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

// ------------------------------------------------------------------------------------------
// Error-state EKF: transition matrix and measurement Jacobians vs numeric differentiation
// ------------------------------------------------------------------------------------------

TEST(ErrorStateEkfTest, TransitionMatrixMatchesNumericPropagation) {
  // As the filter does it: S accumulated over 5 IMU steps, Phi = I + S + S²/2 per interval,
  // intervals chained; compared with propagating perturbed nominal states for 1 s.
  const InsState start = genericState();
  ins::ProcessNoise noise;
  ins::TransitionAccumulator accumulator(noise);
  CovarianceMatrix phi = CovarianceMatrix::Identity();
  ins::ImuRatesFrd raw0 = genericRawRates(), raw1 = raw0;
  const double dt = 0.01;
  const int steps = 100;
  auto propagate = [&](InsState s, bool accumulate) {
    for (int k = 0; k < steps; ++k) {
      raw0.t = start.t + k * dt;
      raw1.t = raw0.t + dt;
      const ins::ImuStep step =
          ins::compensateImuStep(ins::linearImuStep(raw0, raw1), s.imu_errors);
      const ins::StrapdownStepInfo info = ins::strapdownStep(step, s);
      if (!accumulate) continue;
      accumulator.addStep(s, info);
      if (accumulator.stepCount() == 5) {
        phi = ins::multiplyTransitions(accumulator.phi(), phi);
        accumulator.reset();
      }
    }
    return s;
  };
  const InsState nominal_end = propagate(start, true);
  for (int j = 0; j < kStateCount - 1; ++j) {
    const double eps = perturbationScale(j) * 10.0;
    ErrorVector dx = ErrorVector::Zero();
    dx(j) = eps;
    InsState plus = start, minus = start;
    ins::injectErrorState(dx, plus);
    ins::injectErrorState(-dx, minus);
    const ErrorVector column = (ins::errorStateBetween(nominal_end, propagate(plus, false)) -
                                ins::errorStateBetween(nominal_end, propagate(minus, false))) /
                               (2.0 * eps);
    const double norm = std::max(1e-3, column.norm());
    EXPECT_LT((phi.col(j) - column).norm(), 1e-2 * norm)
        << "column " << j << "\nphi " << phi.col(j).transpose() << "\nnum " << column.transpose();
  }
}

TEST(ErrorStateEkfTest, GnssPositionJacobianMatchesNumeric) {
  const ins::GeodeticRad fix{37.00001 * kDegToRad, -121.99999 * kDegToRad, 44.0};
  expectJacobianMatchesNumeric([&](const InsState& x) {
    return ins::gnssPositionMeasurement(x, fix, Eigen::Matrix3d::Identity(),
                                        Eigen::Vector3d(0.5, -0.3, -1.2));
  });
}

TEST(ErrorStateEkfTest, GnssVelocityJacobianMatchesNumeric) {
  expectJacobianMatchesNumeric([&](const InsState& x) {
    return ins::gnssVelocityMeasurement(x, Eigen::Vector3d(10.1, -2.9, 0.1),
                                        Eigen::Matrix3d::Identity(),
                                        Eigen::Vector3d(0.5, -0.3, -1.2), genericRawRates());
  });
}

TEST(ErrorStateEkfTest, ZuptAndZihrJacobiansMatchNumeric) {
  expectJacobianMatchesNumeric([](const InsState& x) { return ins::zuptMeasurement(x, 0.02); });
  // At rest the mean rate is the Earth's; a generic rate (turning, scaled) exercises every column.
  expectJacobianMatchesNumeric(
      [](const InsState& x) { return ins::zihrMeasurement(x, genericRawRates(), 1e-8); });
  ins::ImuRatesFrd earth_rate = genericRawRates();
  const InsState x = genericState();
  earth_rate.angular_rate_frd_radps =
      x.q_ned_from_frd.conjugate() * ins::earthRateNed_radps(x.latitude_rad);
  expectJacobianMatchesNumeric(
      [&](const InsState& s) { return ins::zihrMeasurement(s, earth_rate, 1e-8); });
}

TEST(ErrorStateEkfTest, NhcJacobianWithBoresightAndLeverArmMatchesNumeric) {
  const ins::VehicleMounting mounting = genericMounting();
  expectJacobianMatchesNumeric([&](const InsState& x) {
    return ins::nhcMeasurement(x, mounting, genericRawRates(), 0.1, 0.1);
  });
}

TEST(ErrorStateEkfTest, VehicleSpeedJacobianWithScaleFactorMatchesNumeric) {
  const ins::VehicleMounting mounting = genericMounting();
  expectJacobianMatchesNumeric([&](const InsState& x) {
    return ins::vehicleSpeedMeasurement(x, mounting, genericRawRates(), 10.5, 0.01);
  });
}

TEST(ErrorStateEkfTest, PoseJacobianMatchesNumeric) {
  const ins::GeodeticRad position{37.000002 * kDegToRad, -122.000001 * kDegToRad, 45.3};
  const Eigen::Quaterniond q =
      ins::quaternionFromRotationVector(Eigen::Vector3d(1e-3, -2e-3, 5e-4)) *
      genericState().q_ned_from_frd;
  expectJacobianMatchesNumeric([&](const InsState& x) {
    return ins::poseMeasurement(x, position, q, Eigen::Matrix<double, 6, 6>::Identity());
  });
}

TEST(ErrorStateEkfTest, JosephUpdateKeepsCovarianceSymmetricPositiveDefinite) {
  ins::ErrorStateEkf ekf(ins::ProcessNoise{}, ins::InnovationGateParams{});
  CovarianceMatrix p = CovarianceMatrix::Identity();
  p.diagonal().segment<3>(StateIndex::kGyroBias).setConstant(1e-10);
  ekf.setCovariance(p);
  InsState state = genericState();
  for (int i = 0; i < 50; ++i) {
    const ins::Measurement m = ins::gnssPositionMeasurement(
        state, {state.latitude_rad, state.longitude_rad, state.height_m},
        Eigen::Matrix3d::Identity() * 1e-6, Eigen::Vector3d(0.5, -0.3, -1.2));
    ekf.update(m, 100.0, false, state);
  }
  EXPECT_TRUE(ekf.covarianceHealthy());
  EXPECT_LT((ekf.covariance() - ekf.covariance().transpose()).cwiseAbs().maxCoeff(), 1e-15);
}

// ------------------------------------------------------------------------------------------
// Chi² quantiles and gate decisions
// ------------------------------------------------------------------------------------------

TEST(Chi2Test, KnownQuantiles) {
  // Reference values from standard chi-square tables.
  const struct {
    double p;
    int dof;
    double x;
  } table[] = {{0.95, 1, 3.841459},   {0.99, 1, 6.634897}, {0.95, 2, 5.991465},
               {0.99, 2, 9.210340},   {0.95, 3, 7.814728}, {0.99, 3, 11.344867},
               {0.999, 3, 16.266236}, {0.90, 4, 7.779440}, {0.95, 6, 12.591587},
               {0.999, 6, 22.457744}, {0.5, 2, 1.386294},  {0.01, 5, 0.554298}};
  for (const auto& row : table) {
    EXPECT_NEAR(ins::chi2Quantile(row.p, row.dof), row.x, 2e-6 * row.x) << row.p << " " << row.dof;
    EXPECT_NEAR(ins::chi2Cdf(row.x, row.dof), row.p, 1e-6);
  }
}

namespace {
/** A 1-D position measurement of the first error state with R = 1 (gate tests). */
ins::Measurement measurement(double innovation) {
  ins::Measurement m(ins::UpdateKind::kGnssPosition, 1);
  m.innovation(0) = innovation;
  m.jacobian(0, 0) = 1.0;
  m.noise_covariance(0, 0) = 1.0;
  return m;
}
}  // namespace

TEST(Chi2Test, GateAcceptsBelowAndRejectsAboveThreshold) {
  ins::InnovationGateParams gate;
  gate.probability = 0.99;
  ins::ErrorStateEkf ekf(ins::ProcessNoise{}, gate);
  CovarianceMatrix p = CovarianceMatrix::Identity() * 1e-6;
  p(0, 0) = 3.0;  // S = 3 + 1 = 4 for a 1-D position-north measurement with R = 1
  ekf.setCovariance(p);
  const double threshold = ins::chi2Quantile(0.99, 1);
  EXPECT_DOUBLE_EQ(ekf.gateThreshold(1), threshold);
  InsState state = genericState();
  const InsState before = state;
  const double just_above = std::sqrt(4.0 * threshold) * 1.001;
  const ins::UpdateDecision rejected = ekf.update(measurement(just_above), 1.0, true, state);
  EXPECT_FALSE(rejected.accepted);
  EXPECT_EQ(rejected.reason, ins::DecisionReason::kRejectedChi2);
  EXPECT_NEAR(rejected.lambda, just_above * just_above / 4.0, 1e-12);
  EXPECT_EQ(state.latitude_rad, before.latitude_rad);  // the prediction is kept
  EXPECT_EQ(ekf.covariance()(0, 0), 3.0);
  const double just_below = std::sqrt(4.0 * threshold) * 0.999;
  const ins::UpdateDecision accepted = ekf.update(measurement(just_below), 2.0, true, state);
  EXPECT_TRUE(accepted.accepted);
  EXPECT_EQ(accepted.reason, ins::DecisionReason::kAccepted);
  EXPECT_NE(state.latitude_rad, before.latitude_rad);
}

TEST(Chi2Test, LockoutGuardReadmitsWithInflatedR) {
  ins::InnovationGateParams gate;
  gate.lockout_rejection_count = 3;
  gate.lockout_min_duration_s = 0.0;  // the count alone (the duration rule: its own test)
  gate.lockout_covariance_growth_ratio = 1.5;
  // The covariance grows only while the filter rejects (the measurements kept coming and kept
  // disagreeing): the bounded pull, with lockout_readmission "inflate_noise" and with
  // "by_cause"; "inflate_covariance" (the default) inflates P instead.
  for (const std::string mode : {"inflate_noise", "by_cause", "inflate_covariance"}) {
    gate.lockout_readmission = mode;
    ins::ErrorStateEkf ekf(ins::ProcessNoise{}, gate);
    InsState state = genericState();
    std::vector<ins::UpdateDecision> decisions;
    for (int i = 0; i < 3; ++i) {
      CovarianceMatrix p = CovarianceMatrix::Identity() * 1e-6;
      p(0, 0) = 1.0 + i;  // the predicted covariance grows while the filter rejects
      ekf.setCovariance(p);
      decisions.push_back(ekf.update(measurement(50.0), i, true, state));
    }
    EXPECT_EQ(decisions[0].reason, ins::DecisionReason::kRejectedChi2) << mode;
    EXPECT_EQ(decisions[1].reason, ins::DecisionReason::kRejectedChi2) << mode;
    EXPECT_EQ(decisions[2].reason, ins::DecisionReason::kReadmittedAfterLockout) << mode;
    EXPECT_TRUE(decisions[2].accepted) << mode;
    if (mode == "inflate_covariance") {
      EXPECT_EQ(decisions[2].r_inflation, 1.0);
      EXPECT_GT(decisions[2].covariance_inflation, 1.0);
    } else {
      EXPECT_GT(decisions[2].r_inflation, 4.0) << mode;
      EXPECT_EQ(decisions[2].covariance_inflation, 1.0) << mode;
    }
  }
  InsState state = genericState();
  gate.lockout_readmission = "inflate_noise";
  // Without covariance growth (e.g. one persistent outlier), nothing is re-admitted.
  ins::ErrorStateEkf steady(ins::ProcessNoise{}, gate);
  CovarianceMatrix p = CovarianceMatrix::Identity() * 1e-6;
  p(0, 0) = 1.0;
  steady.setCovariance(p);
  for (int i = 0; i < 10; ++i) {
    EXPECT_FALSE(steady.update(measurement(50.0), i, true, state).accepted);
  }
}

TEST(Chi2Test, LockoutGuardWaitsForRejectionsToPersist) {
  // 10 Hz fixes, all far outside the gate, the covariance well above its last gate pass: the
  // guard re-admits only once the rejections have lasted lockout_min_duration_s (3 s).
  ins::InnovationGateParams gate;
  ins::ErrorStateEkf ekf(ins::ProcessNoise{}, gate);
  InsState state = genericState();
  CovarianceMatrix p = CovarianceMatrix::Identity() * 1e-6;
  p(0, 0) = 1.0;
  ekf.setCovariance(p);
  EXPECT_TRUE(ekf.update(measurement(0.5), 10.0, true, state).accepted);
  int first_readmission = -1;
  for (int k = 1; k <= 50 && first_readmission < 0; ++k) {
    p = CovarianceMatrix::Identity() * 1e-6;
    p(0, 0) = 10.0;
    ekf.setCovariance(p);
    const auto d = ekf.update(measurement(30.0), 10.0 + 0.1 * k, true, state);
    if (d.reason == ins::DecisionReason::kReadmittedAfterLockout) first_readmission = k;
    else EXPECT_EQ(d.reason, ins::DecisionReason::kRejectedChi2) << k;
  }
  EXPECT_EQ(first_readmission, 31);  // rejections from k = 1 (t = 10.1 s) to 10.1 + 3 s
}

TEST(Chi2Test, LockoutGuardReadmitsAfterAnOutageAndKeepsReadmitting) {
  // The covariance grew during an outage (before the first rejection): measured against the
  // last gate pass, the guard re-admits after the count, then every further rejection.
  ins::InnovationGateParams gate;
  gate.lockout_rejection_count = 3;
  gate.lockout_min_duration_s = 0.0;
  ins::ErrorStateEkf ekf(ins::ProcessNoise{}, gate);
  InsState state = genericState();
  auto with_variance = [&ekf](double variance) {
    CovarianceMatrix p = CovarianceMatrix::Identity() * 1e-6;
    p(0, 0) = variance;
    ekf.setCovariance(p);
  };
  with_variance(1.0);
  EXPECT_EQ(ekf.update(measurement(0.5), 0.0, true, state).reason, ins::DecisionReason::kAccepted);
  std::vector<ins::DecisionReason> reasons;
  for (int i = 1; i <= 5; ++i) {
    with_variance(10.0);  // the same grown covariance each time (the outage is over)
    reasons.push_back(ekf.update(measurement(30.0), i, true, state).reason);
  }
  EXPECT_EQ(reasons[0], ins::DecisionReason::kRejectedChi2);
  EXPECT_EQ(reasons[1], ins::DecisionReason::kRejectedChi2);
  for (int i = 2; i < 5; ++i) EXPECT_EQ(reasons[i], ins::DecisionReason::kReadmittedAfterLockout);
  // The covariance had grown before the first rejection (an outage): with the default policy
  // and with by_cause the navigation covariance is inflated so that the innovation sits at the
  // gate: 30² / (a 10 + 1) = threshold.
  for (const std::string mode : {"inflate_covariance", "by_cause"}) {
    gate.lockout_readmission = mode;
    ins::ErrorStateEkf fresh(ins::ProcessNoise{}, gate);
    CovarianceMatrix p = CovarianceMatrix::Identity() * 1e-6;
    p(0, 0) = 1.0;
    fresh.setCovariance(p);
    fresh.update(measurement(0.5), 0.0, true, state);
    ins::UpdateDecision last;
    for (int i = 1; i <= 3; ++i) {
      p = CovarianceMatrix::Identity() * 1e-6;
      p(0, 0) = 10.0;
      fresh.setCovariance(p);
      last = fresh.update(measurement(30.0), i, true, state);
    }
    const double threshold = ins::chi2Quantile(0.99, 1);
    EXPECT_EQ(last.reason, ins::DecisionReason::kReadmittedAfterLockout);
    EXPECT_EQ(last.r_inflation, 1.0);
    EXPECT_NEAR(last.covariance_inflation, (900.0 / threshold - 1.0) / 10.0, 1e-6);
  }
  // A measurement inside the gate resets the guard: the next outlier is rejected again.
  with_variance(1.0);
  EXPECT_EQ(ekf.update(measurement(0.5), 6.0, true, state).reason, ins::DecisionReason::kAccepted);
  with_variance(10.0);
  EXPECT_EQ(ekf.update(measurement(30.0), 7.0, true, state).reason,
            ins::DecisionReason::kRejectedChi2);
}

// ------------------------------------------------------------------------------------------
// Filter core on simulated data: alignment, fault isolation, bad input
// ------------------------------------------------------------------------------------------

struct SimulatedDrive {
  std::vector<ImuSample> imu;
  std::vector<sim::GnssEpoch> gnss;
};

SimulatedDrive simulateLoop(double duration_s, uint64_t seed, double gnss_rate_hz,
                            const sim::GnssGeneratorParams& gnss_template,
                            const sim::SplineTrajectory& loop) {
  sim::ImuGeneratorParams imu_params;
  imu_params.seed = seed;
  sim::ImuGenerator imu(kDatum, imu_params);
  sim::GnssGeneratorParams gnss_params = gnss_template;
  gnss_params.rate_hz = gnss_rate_hz;
  gnss_params.seed = seed + 1000;
  sim::GnssGenerator gnss(kDatum, gnss_params);
  SimulatedDrive drive;
  drive.imu = imu.generate(loop, 0.0, duration_s);
  drive.gnss = gnss.generate(loop, 0.0, duration_s);
  return drive;
}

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

sim::GnssGeneratorParams nominalGnss() {
  sim::GnssGeneratorParams p;
  p.white_sigma_horizontal_m = 1.0;
  p.white_sigma_vertical_m = 2.0;
  p.reported_sigma_horizontal_m = 1.0;
  p.reported_sigma_vertical_m = 2.0;
  p.velocity_white_sigma_mps = 0.05;
  p.reported_velocity_sigma_mps = 0.05;
  return p;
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
  std::printf("[ measured ] noise scale after 60 s: SBAS min %.1f (%d fixes, (1.5/0.05)^2 = 900), "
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

TEST(ErrorStateEkfBadInputTest, HorizontalVerticalTestKeepsTheHorizontalOfAHeightOutlier) {
  const sim::SplineTrajectory loop =
      sim::SplineTrajectory::rectangleLoop(0.0, 300.0, 150.0, 10.0, 2);
  SimulatedDrive drive = simulateLoop(40.0, 9, 1.0, nominalGnss(), loop);
  for (sim::GnssEpoch& e : drive.gnss)
    if (std::abs(e.fix.t - 30.0) < 1e-9) e.fix.height_m += 50.0;  // an NLOS height jump
  const auto decisions_at_30s = [&](const std::string& test) {
    ins::InsGnssParams params = tacticalParams();
    params.gnss_position_test = test;
    ins::InsGnssCore core(params);
    core.setDatum(kDatum);
    core.initializeFromReference(loop.at(0.0).navState());
    feedInOrder(core, drive.imu, drive.gnss, true);
    std::map<ins::UpdateKind, bool> accepted;
    for (const ins::UpdateDecision& d : core.decisions())
      if (std::abs(d.t - 30.0) < 1e-9 && d.kind != ins::UpdateKind::kGnssVelocity)
        accepted[d.kind] = d.accepted;
    return accepted;
  };
  const auto joint = decisions_at_30s("joint");
  ASSERT_EQ(joint.count(ins::UpdateKind::kGnssPosition), 1u);
  EXPECT_FALSE(joint.at(ins::UpdateKind::kGnssPosition));  // the whole fix is lost
  const auto split = decisions_at_30s("horizontal_vertical");
  ASSERT_EQ(split.count(ins::UpdateKind::kGnssHorizontal), 1u);
  EXPECT_TRUE(split.at(ins::UpdateKind::kGnssHorizontal));
  EXPECT_FALSE(split.at(ins::UpdateKind::kGnssVertical));
}

TEST(ErrorStateEkfBadInputTest, FarAwayFixIsIsolatedNotFused) {
  const sim::SplineTrajectory loop =
      sim::SplineTrajectory::rectangleLoop(0.0, 300.0, 150.0, 10.0, 2);
  SimulatedDrive drive = simulateLoop(60.0, 7, 1.0, nominalGnss(), loop);
  // Epoch 30 s: 1000 km to the north (about 9 degrees of latitude).
  for (sim::GnssEpoch& e : drive.gnss) {
    if (std::abs(e.fix.t - 30.0) < 1e-9) e.fix.latitude_deg += 1000e3 / 111e3;
  }
  ins::InsGnssCore core(tacticalParams());
  core.setDatum(kDatum);
  core.initializeFromReference(loop.at(0.0).navState());
  double jump_m = 0.0;
  Eigen::Vector3d before_fix = Eigen::Vector3d::Zero();
  feedInOrder(core, drive.imu, drive.gnss, true, [&](const ImuSample& s) {
    if (std::abs(s.t - 29.99) < 1e-6) before_fix = core.navState()->position_enu_m;
    if (std::abs(s.t - 30.01) < 1e-6)
      jump_m = (core.navState()->position_enu_m - before_fix).norm();
  });
  int far_rejected = 0, accepted_positions = 0;
  for (const ins::UpdateDecision& d : core.decisions()) {
    if (d.kind != ins::UpdateKind::kGnssPosition) continue;
    if (std::abs(d.t - 30.0) < 1e-9) {
      EXPECT_FALSE(d.accepted);
      EXPECT_EQ(d.reason, ins::DecisionReason::kRejectedChi2);
      EXPECT_GT(d.lambda, 1e6);
      ++far_rejected;
    } else if (d.accepted) {
      ++accepted_positions;
    }
  }
  EXPECT_EQ(far_rejected, 1);
  EXPECT_GE(accepted_positions, 55);
  EXPECT_LT(jump_m, 0.5);  // 20 ms of motion at 10 m/s, no jump toward the fault
  const sim::TrajectorySample truth = loop.at(core.navState()->t);
  EXPECT_LT((core.navState()->position_enu_m - truth.position_enu_m).norm(), 2.0);
}

TEST(ErrorStateEkfBadInputTest, ImuGapPropagatesWithWarningCount) {
  const sim::StraightLineTrajectory line(0.0, 20.0, {0.0, 0.0, 0.0}, 0.2, 0.0, 0.0, 10.0, 0.0);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  ins::InsGnssCore core(tacticalParams());
  core.setDatum(kDatum);
  core.initializeFromReference(line.at(0.0).navState());
  for (int k = 1; k <= 1000; ++k) {
    if (k > 400 && k < 450) continue;  // 0.5 s without IMU data
    core.processImu(generator.idealSample(line.at(k * 0.01)));
  }
  EXPECT_EQ(core.counters().imu_gaps, 1);
  ASSERT_TRUE(core.isInitialized());
  EXPECT_NEAR(core.insState().t, 10.0, 1e-9);
  EXPECT_LT((core.navState()->position_enu_m - line.at(10.0).position_enu_m).norm(), 0.05);
}

TEST(ErrorStateEkfBadInputTest, NanAndBackwardsSamplesSkippedAndCounted) {
  const sim::StraightLineTrajectory still(0.0, 20.0, {0.0, 0.0, 0.0}, 0.2, 0.0, 0.0, 0.0, 0.0);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  ins::InsGnssCore core(tacticalParams());
  core.setDatum(kDatum);
  core.initializeFromReference(still.at(0.0).navState());
  for (int k = 1; k <= 500; ++k) {
    ImuSample s = generator.idealSample(still.at(k * 0.01));
    if (k == 100) s.specific_force_mps2.x() = std::numeric_limits<double>::quiet_NaN();
    if (k == 200) s.angular_rate_radps.z() = std::numeric_limits<double>::infinity();
    core.processImu(s);
    if (k == 300) core.processImu(generator.idealSample(still.at(2.5)));   // backwards
    if (k == 301) core.processImu(generator.idealSample(still.at(3.01)));  // duplicate
  }
  EXPECT_EQ(core.counters().imu_nonfinite_skipped, 2);
  EXPECT_EQ(core.counters().imu_backwards_skipped, 2);
  EXPECT_EQ(core.counters().imu_samples, 498);
  EXPECT_TRUE(ins::isFinite(core.insState()));
  EXPECT_LT((core.navState()->position_enu_m - still.at(5.0).position_enu_m).norm(), 0.01);
}

TEST(ErrorStateEkfBadInputTest, FixWithoutStatusIgnoredAndUnknownCovarianceUsesDefault) {
  const sim::StraightLineTrajectory line(0.0, 20.0, {0.0, 0.0, 0.0}, 0.2, 0.0, 0.0, 10.0, 0.0);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  sim::GnssGenerator gnss(kDatum, nominalGnss());
  std::vector<sim::GnssEpoch> epochs = gnss.generate(line, 0.0, 5.0);
  epochs[10].fix.status = GnssFixStatus::kNoFix;
  epochs[20].fix.covariance_known = false;
  epochs[30].fix.latitude_deg = std::numeric_limits<double>::quiet_NaN();
  ins::InsGnssCore core(tacticalParams());
  core.setDatum(kDatum);
  core.initializeFromReference(line.at(0.0).navState());
  std::vector<ImuSample> imu;
  for (int k = 1; k <= 500; ++k) imu.push_back(generator.idealSample(line.at(k * 0.01)));
  feedInOrder(core, imu, epochs, false);
  EXPECT_EQ(core.counters().fixes_without_status_ignored, 1);
  EXPECT_EQ(core.counters().fixes_default_covariance, 1);
  EXPECT_EQ(core.counters().fixes_nonfinite_skipped, 1);
  int position_decisions = 0;
  for (const ins::UpdateDecision& d : core.decisions()) {
    position_decisions += d.kind == ins::UpdateKind::kGnssPosition;
  }
  EXPECT_EQ(position_decisions, static_cast<int>(epochs.size()) - 2);
}

TEST(ErrorStateEkfBadInputTest, NanStateDetectedAndReinitialized) {
  const sim::StraightLineTrajectory line(0.0, 20.0, {0.0, 0.0, 0.0}, 0.2, 0.0, 0.0, 10.0, 0.0);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  ins::InsGnssCore core(tacticalParams());
  core.setDatum(kDatum);
  core.initializeFromReference(line.at(0.0).navState());
  std::vector<ins::DivergenceReport> reports;
  core.setDivergenceHook([&](const ins::DivergenceReport& r) { reports.push_back(r); });
  for (int k = 1; k <= 300; ++k) {
    if (k == 150) core.nominalStateForTesting().velocity_ned_mps.x() = std::nan("");
    core.processImu(generator.idealSample(line.at(k * 0.01)));
  }
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].reason, "nonfinite_state");
  EXPECT_TRUE(reports[0].recovered);
  EXPECT_EQ(core.counters().divergences, 1);
  EXPECT_EQ(core.counters().reinitializations, 1);
  EXPECT_TRUE(core.isInitialized());
  EXPECT_TRUE(ins::isFinite(core.insState()));
  EXPECT_TRUE(core.navState()->covariance.allFinite());
}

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
  start.attitude =
      Eigen::AngleAxisd(params.initial_heading_sigma_deg * kDegToRad * normal(rng),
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
    std::printf("[ measured ] seed %d: heading error %.3f deg, sigma %.3f deg (initial %.3f), "
                "%d ZIHR updates\n",
                seed, p.error_rad / kDegToRad, p.sigma_rad / kDegToRad,
                p.initial_sigma_rad / kDegToRad, p.zihr_updates);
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

TEST(ErrorStateEkfPoseTest, FusePoseCorrectsLateAndGatesFarPoses) {
  const sim::StraightLineTrajectory line(0.0, 20.0, {0.0, 0.0, 0.0}, 0.2, 0.0, 0.0, 10.0, 0.0);
  const sim::ImuGenerator generator(kDatum, sim::ImuGeneratorParams::noiseFree(100.0));
  ins::InsGnssCore core(tacticalParams());
  core.setDatum(kDatum);
  NavState start = line.at(0.0).navState();
  start.position_enu_m.x() += 2.0;  // 2 m wrong, within the 5 m initial sigma
  core.initializeFromReference(start);
  const Eigen::Matrix<double, 6, 6> covariance =
      (Eigen::Matrix<double, 6, 1>() << 0.01, 0.01, 0.01, 1e-6, 1e-6, 1e-6).finished().asDiagonal();
  for (int k = 1; k <= 300; ++k) {
    core.processImu(generator.idealSample(line.at(k * 0.01)));
    if (k == 100) {  // a LiDAR pose of 0.95 s arriving at 1.00 s (50 ms latency)
      const sim::TrajectorySample truth = line.at(0.95);
      core.fusePose(0.95, truth.position_enu_m, truth.q_enu_from_flu, covariance);
    }
    if (k == 200) {  // 100 m off: isolated
      const sim::TrajectorySample truth = line.at(2.0);
      core.fusePose(2.0, truth.position_enu_m + Eigen::Vector3d(100.0, 0.0, 0.0),
                    truth.q_enu_from_flu, covariance);
    }
  }
  std::vector<ins::UpdateDecision> poses;
  for (const ins::UpdateDecision& d : core.decisions()) {
    if (d.kind == ins::UpdateKind::kPose) poses.push_back(d);
  }
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_TRUE(poses[0].accepted);
  EXPECT_EQ(poses[0].dim, 6);
  EXPECT_FALSE(poses[1].accepted);
  EXPECT_LT((core.navState()->position_enu_m - line.at(3.0).position_enu_m).norm(), 0.3);
}

/** Counts the fields a Params visit() lists and checks each default is inside its range. */
struct CheckingVisitor {
  std::set<std::string> keys;
  std::vector<std::string> problems;
  void note(const std::string& key) {
    if (!keys.insert(key).second) problems.push_back("duplicate " + key);
  }
  void number(const std::string& key, double& value, double min_value, double max_value) {
    note(key);
    if (!(value >= min_value && value <= max_value)) problems.push_back("out of range " + key);
  }
  void integer(const std::string& key, int& value, int min_value, int max_value) {
    note(key);
    if (value < min_value || value > max_value) problems.push_back("out of range " + key);
  }
  void boolean(const std::string& key, bool&) { note(key); }
  void text(const std::string& key, std::string&) { note(key); }
  void choice(const std::string& key, std::string& value, const std::vector<std::string>& allowed) {
    note(key);
    if (std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
      problems.push_back("bad choice " + key);
    }
  }
  void vector(const std::string& key, std::vector<double>& value, size_t length) {
    note(key);
    if (value.size() != length) problems.push_back("bad length " + key);
  }
};

TEST(ErrorStateEkfParamsTest, VisitListsEveryKeyOnceWithDefaultsInRange) {
  ins::InsGnssParams params;
  CheckingVisitor visitor;
  params.visit(visitor);
  EXPECT_TRUE(visitor.problems.empty()) << visitor.problems.front();
  EXPECT_GE(visitor.keys.size(), 70u);
  EXPECT_EQ(visitor.keys.count("fault_isolation_probability"), 1u);
}

// ------------------------------------------------------------------------------------------
// RTS smoother
// ------------------------------------------------------------------------------------------

TEST(RtsSmootherTest, PackedCovarianceRoundTrips) {
  CovarianceMatrix a = CovarianceMatrix::Random();
  a = a * a.transpose();
  a = 0.5 * (a + a.transpose()).eval();
  EXPECT_EQ(ins::unpackCovariance(ins::packCovariance(a)), a);
}

TEST(RtsSmootherTest, SmoothedRmseBelowForwardRmseOnSimulatedDrive) {
  const sim::SplineTrajectory loop =
      sim::SplineTrajectory::rectangleLoop(0.0, 300.0, 150.0, 10.0, 2);
  sim::GnssGeneratorParams gnss_params = nominalGnss();
  gnss_params.outages.push_back({60.0, 30.0});  // 30 s outage
  const SimulatedDrive drive = simulateLoop(150.0, 11, 1.0, gnss_params, loop);
  ins::InsGnssParams params = tacticalParams();
  params.store_forward_pass = true;
  ins::InsGnssCore core(params);
  core.setDatum(kDatum);
  NavState start = loop.at(0.0).navState();
  start.position_enu_m += Eigen::Vector3d(1.0, -1.0, 0.5);  // a wrong start the smoother fixes
  core.initializeFromReference(start);
  feedInOrder(core, drive.imu, drive.gnss, true);
  const std::vector<ins::SmoothedEpoch> smoothed = core.smooth();
  const std::vector<ins::ForwardEpoch>& forward = core.forwardPass().epochs();
  ASSERT_EQ(smoothed.size(), forward.size());
  ASSERT_GT(forward.size(), 500u);
  const ins::MapFrame map(kDatum);
  double forward_sq = 0.0, smoothed_sq = 0.0, forward_outage_max = 0.0, smoothed_outage_max = 0.0;
  for (size_t k = 0; k < forward.size(); ++k) {
    const Eigen::Vector3d truth = loop.at(forward[k].t).position_enu_m;
    const double ef = (map.positionEnu(forward[k].updated) - truth).norm();
    const double es = (map.positionEnu(smoothed[k].state) - truth).norm();
    forward_sq += ef * ef;
    smoothed_sq += es * es;
    if (forward[k].t > 60.0 && forward[k].t < 90.0) {
      forward_outage_max = std::max(forward_outage_max, ef);
      smoothed_outage_max = std::max(smoothed_outage_max, es);
    }
  }
  const double forward_rmse = std::sqrt(forward_sq / forward.size());
  const double smoothed_rmse = std::sqrt(smoothed_sq / forward.size());
  std::printf(
      "[ measured ] 3D RMSE forward %.3f m, RTS %.3f m; max in 30 s outage forward %.3f m, RTS "
      "%.3f m\n",
      forward_rmse, smoothed_rmse, forward_outage_max, smoothed_outage_max);
  EXPECT_LT(smoothed_rmse, 0.8 * forward_rmse);
  EXPECT_LT(smoothed_outage_max, forward_outage_max);
  // Between epochs the smoothed correction is interpolated onto the forward state.
  const std::optional<InsState> mid = core.insStateAt(120.005);
  ASSERT_TRUE(mid.has_value());
  const InsState smoothed_mid = ins::smoothedStateAt(smoothed, *mid);
  EXPECT_LT((map.positionEnu(smoothed_mid) - loop.at(120.005).position_enu_m).norm(), 1.5);
}

// ------------------------------------------------------------------------------------------
// IMU and GNSS generators
// ------------------------------------------------------------------------------------------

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
