/**
 * The correlated GNSS error state (gnss_correlated_error_fraction): the filter's position
 * covariance against an independent two-state Kalman filter of the same model, and the position
 * NEES of a drive whose GNSS error holds Gauss-Markov multipath, with and without the state.
 */
#include "ins_filter_test_support.h"

#include <error_state_ekf.h>
#include <ins_state.h>
#include <measurement_models.h>
#include <kinematic_trajectory.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace ins_ndt_fdie {
namespace {

using ins::CovarianceMatrix;
using ins::StateIndex;

constexpr double kTau = 20.0;            // [s] correlation time
constexpr double kCorrelatedVar = 0.04;  // [m²] steady state of the correlated error
constexpr double kWhiteVar = 0.09;       // [m²] white part of every fix
constexpr double kFixInterval = 0.1;     // [s]

/** Reference: per axis x = [position, correlated error], z = position + error + white noise,
 *  the position constant, the error a Gauss-Markov process discretized exactly. */
struct TwoStateFilter {
  Eigen::Matrix2d p;
  void predict(double dt) {
    const double phi = std::exp(-dt / kTau);
    p(0, 1) *= phi;
    p(1, 0) *= phi;
    p(1, 1) = phi * phi * p(1, 1) + kCorrelatedVar * (1.0 - phi * phi);
  }
  void update() {
    const Eigen::RowVector2d h(1.0, 1.0);
    const double s = (h * p * h.transpose())(0, 0) + kWhiteVar;
    const Eigen::Vector2d k = p * h.transpose() / s;
    p = (Eigen::Matrix2d::Identity() - k * h) * p;
  }
};

TEST(GnssCorrelatedErrorTest, PositionCovarianceEqualsTheTwoStateFilterOfTheSameModel) {
  ins::ProcessNoise noise;  // a perfect IMU: only the correlated GNSS error moves
  noise.gnss_error_time_constant_s = kTau;
  ins::InnovationGateParams gate;
  ins::ErrorStateEkf ekf(noise, gate);
  ekf.setGnssErrorVariance(Eigen::Vector3d::Constant(kCorrelatedVar));
  CovarianceMatrix p0 = CovarianceMatrix::Zero();
  p0.diagonal().segment<3>(StateIndex::kPosition).setConstant(4.0);
  p0.diagonal().segment<3>(StateIndex::kGnssError).setConstant(kCorrelatedVar);
  ekf.setCovariance(p0);
  TwoStateFilter reference;
  reference.p << 4.0, 0.0, 0.0, kCorrelatedVar;

  ins::InsState state = ins_test::genericState();
  state.velocity_ned_mps.setZero();
  state.q_ned_from_frd.setIdentity();
  ins::StrapdownStepInfo step;
  step.dt_s = 0.01;
  step.mean_specific_force_frd_mps2 = Eigen::Vector3d(0.0, 0.0, -9.8);
  for (int epoch = 0; epoch < 600; ++epoch) {  // 60 s of fixes
    for (int k = 0; k < 10; ++k) ekf.accumulateStep(state, step);
    ekf.propagateCovariance();
    reference.predict(kFixInterval);
    ins::Measurement m(ins::UpdateKind::kGnssPosition, 3);
    m.innovation.setZero();
    m.jacobian.block<3, 3>(0, StateIndex::kPosition).setIdentity();
    m.jacobian.block<3, 3>(0, StateIndex::kGnssError).setIdentity();
    m.noise_covariance = Eigen::Matrix3d::Identity() * kWhiteVar;
    ekf.update(m, state.t, false, state);
    reference.update();
  }
  const CovarianceMatrix& p = ekf.covariance();
  std::printf("[ measured ] position variance %.6f m², two-state reference %.6f m²\n", p(0, 0),
              reference.p(0, 0));
  // North and east; the down axis also carries the vertical channel's gravity-gradient
  // coupling of position and velocity (2 g / R), 0.7 % of its variance after 60 s.
  for (int axis = 0; axis < 3; ++axis) {
    const double tolerance = axis < 2 ? 2e-3 : 1.5e-2;
    EXPECT_NEAR(p(axis, axis), reference.p(0, 0), tolerance * reference.p(0, 0));
    const int e = StateIndex::kGnssError + axis;
    EXPECT_NEAR(p(e, e), reference.p(1, 1), tolerance * reference.p(1, 1));
    EXPECT_NEAR(p(axis, e), reference.p(0, 1), tolerance * std::abs(reference.p(0, 1)));
  }
  // The correlated error does not average down as white noise would: after 600 fixes of
  // white noise alone the variance would be about kWhiteVar / 600.
  EXPECT_GT(p(0, 0), 0.3 * kCorrelatedVar);
}

struct VarianceCase {
  const char* name;
  Eigen::Vector3d scales;
  Eigen::Vector3d expected;  ///< [m²] for fraction 0.25 of diag(0.16, 0.36, 1.0)
};

class CorrelatedGnssErrorVarianceTest : public ::testing::TestWithParam<VarianceCase> {};

TEST_P(CorrelatedGnssErrorVarianceTest, IsTheFractionOfTheScaledReportedVariance) {
  const Eigen::Matrix3d reported = Eigen::Vector3d(0.16, 0.36, 1.0).asDiagonal();
  const Eigen::Vector3d v = ins::correlatedGnssErrorVariance(reported, 0.25, GetParam().scales);
  EXPECT_TRUE(v.isApprox(GetParam().expected, 1e-12)) << v.transpose();
}

INSTANTIATE_TEST_SUITE_P(
    Scales, CorrelatedGnssErrorVarianceTest,
    ::testing::Values(VarianceCase{"unscaled", Eigen::Vector3d::Ones(), {0.04, 0.09, 0.25}},
                      VarianceCase{
                          "horizontal_54_vertical_2", {54.0, 54.0, 2.0}, {2.16, 4.86, 0.5}}),
    [](const ::testing::TestParamInfo<VarianceCase>& info) {
      return std::string(info.param.name);
    });

/** Position NEES of a drive whose fixes carry Gauss-Markov multipath (the simulator's model). */
struct NeesCase {
  const char* name;
  double correlated_fraction;
  double min_nees, max_nees;  ///< bounds on the mean 3-dof position NEES
  /** The receiver reports its sigma divided by this (an overconfident receiver): > 1 turns on
   *  the learnt noise scale (gnss_noise_scale_adaptive). */
  double underreporting = 1.0;
  bool noise_scaled = false;  ///< gnss_correlated_error_noise_scaled
};

class GnssCorrelatedErrorNeesTest : public ::testing::TestWithParam<NeesCase> {};

TEST_P(GnssCorrelatedErrorNeesTest, PositionNeesOverSeeds) {
  const NeesCase& c = GetParam();
  const sim::SplineTrajectory loop =
      sim::SplineTrajectory::rectangleLoop(0.0, 300.0, 150.0, 10.0, 2);
  sim::GnssGeneratorParams gnss = ins_test::nominalGnss();
  gnss.white_sigma_horizontal_m = 0.3;
  gnss.white_sigma_vertical_m = 0.6;
  gnss.multipath_sigma_horizontal_m = 0.2;
  gnss.multipath_sigma_vertical_m = 0.4;
  gnss.multipath_time_constant_s = kTau;
  gnss.reported_sigma_horizontal_m = std::sqrt(0.3 * 0.3 + 0.2 * 0.2) / c.underreporting;
  gnss.reported_sigma_vertical_m = std::sqrt(0.6 * 0.6 + 0.4 * 0.4) / c.underreporting;
  double nees_sum = 0.0;
  int epochs = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {  // two laps of 900 m at 10 m/s each
    const ins_test::SimulatedDrive drive = ins_test::simulateLoop(175.0, seed, 10.0, gnss, loop);
    ins::InsGnssParams params = ins_test::tacticalParams();
    params.gnss_correlated_error_fraction = c.correlated_fraction;
    params.gnss_correlated_error_time_constant_s = kTau;
    params.gnss_noise_scale_adaptive = c.underreporting > 1.0;
    params.gnss_correlated_error_noise_scaled = c.noise_scaled;
    ins::InsGnssCore core(params);
    core.setDatum(ins_test::kDatum);
    core.initializeFromReference(loop.at(0.0).navState());
    double next_t = 60.0;  // after the start's transient, one epoch per second
    ins_test::feedInOrder(core, drive.imu, drive.gnss, true, [&](const ImuSample& sample) {
      if (sample.t < next_t) return;
      next_t += 1.0;
      const std::optional<NavState> nav = core.navState();
      if (!nav) return;
      const Eigen::Vector3d error = nav->position_enu_m - loop.at(nav->t).position_enu_m;
      const Eigen::Matrix3d cov = nav->covariance.topLeftCorner<3, 3>();
      nees_sum += error.dot(cov.ldlt().solve(error));
      ++epochs;
    });
  }
  ASSERT_GT(epochs, 800);
  const double nees = nees_sum / epochs;
  std::printf("[ measured ] %s: mean position NEES %.2f over %d epochs (3 dof)\n", c.name, nees,
              epochs);
  EXPECT_GT(nees, c.min_nees);
  EXPECT_LT(nees, c.max_nees);
}

INSTANTIATE_TEST_SUITE_P(Models, GnssCorrelatedErrorNeesTest,
                         ::testing::Values(NeesCase{"white", 0.0, 6.0, 1e9},
                                           NeesCase{"correlated", 0.04 / 0.13, 1.5, 4.5},
                                           // A receiver reporting a third of its sigma: the
                                           // learnt scale (about 9) inflating the white share
                                           // only leaves the correlated one a ninth of its
                                           // size, fused nearly as white; scaling both
                                           // shares restores the model.
                                           NeesCase{"underreported_white_share_scaled", 0.04 / 0.13,
                                                    6.0, 1e9, 3.0, false},
                                           NeesCase{"underreported_both_shares_scaled", 0.04 / 0.13,
                                                    1.5, 4.5, 3.0, true}),
                         [](const ::testing::TestParamInfo<NeesCase>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace ins_ndt_fdie
