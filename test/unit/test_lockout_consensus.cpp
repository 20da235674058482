/** @brief The lock-out guard's run of rejections: restarted by a gap (an outage), and the
 * consensus re-admission of a steady disagreement (lockout_consensus_s). */
#include <gtest/gtest.h>

#include "error_state_ekf.h"

#include <optional>
#include <random>
#include <tuple>

namespace ins_ndt_fdie {
namespace {

using ins::CovarianceMatrix;
using ins::DecisionReason;
using ins::InsState;
using ins::Measurement;
using ins::StateIndex;

InsState genericState() {
  InsState s;
  s.latitude_rad = 0.6;
  s.longitude_rad = 0.2;
  s.height_m = 50.0;
  return s;
}

/** A horizontal position fix with innovation `offset_m` (north, east), sigma 0.5 m. */
Measurement horizontalFix(const Eigen::Vector2d& offset_m) {
  Measurement m(ins::UpdateKind::kGnssHorizontal, 2);
  m.innovation = offset_m;
  m.jacobian.setZero();
  m.jacobian(0, StateIndex::kPosition) = 1.0;
  m.jacobian(1, StateIndex::kPosition + 1) = 1.0;
  m.noise_covariance = Eigen::Matrix2d::Identity() * 0.25;
  return m;
}

ins::InnovationGateParams gateWithConsensus(double consensus_s) {
  ins::InnovationGateParams gate;
  gate.lockout_rejection_count = 5;
  gate.lockout_min_duration_s = 1.0;
  gate.lockout_covariance_growth_ratio = 1e6;  // only the consensus can re-admit
  gate.lockout_consensus_s = consensus_s;
  return gate;
}

/** 10 Hz fixes for 20 s against a steady prediction (P = 0.01 m² per axis), innovation
 *  `offset(t)` plus white noise of the fixes' sigma; the time of the first re-admission. */
template <class Offset>
std::optional<double> firstReadmission(const ins::InnovationGateParams& gate, Offset offset) {
  ins::ErrorStateEkf ekf(ins::ProcessNoise{}, gate);
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (int k = 0; k < 200; ++k) {
    const double t = 0.1 * k;
    CovarianceMatrix p = CovarianceMatrix::Identity() * 1e-6;
    p(0, 0) = p(1, 1) = 0.01;
    ekf.setCovariance(p);  // the other sensors hold the prediction (no growth)
    InsState state = genericState();
    const Eigen::Vector2d innovation = offset(t) + Eigen::Vector2d(noise(random), noise(random));
    const ins::UpdateDecision d = ekf.update(horizontalFix(innovation), t, true, state);
    if (d.reason == DecisionReason::kReadmittedAfterLockout) {
      EXPECT_GT(d.covariance_inflation, 1.0);  // the prediction gives way
      return t;
    }
    EXPECT_EQ(d.reason, DecisionReason::kRejectedChi2) << "t " << t;
  }
  return std::nullopt;
}

}  // namespace

/** (consensus_s, re-admitted at about that time) for a steady 6 m offset. */
class LockoutConsensusTest : public ::testing::TestWithParam<std::tuple<double, bool>> {};

TEST_P(LockoutConsensusTest, ASteadyOffsetIsReadmittedAfterTheConsensusTime) {
  const auto [consensus_s, readmitted] = GetParam();
  const std::optional<double> t = firstReadmission(
      gateWithConsensus(consensus_s), [](double) { return Eigen::Vector2d(6.0, 0.0); });
  ASSERT_EQ(t.has_value(), readmitted);
  if (t) EXPECT_NEAR(*t, consensus_s, 0.11);
}

INSTANTIATE_TEST_SUITE_P(ConsensusTimes, LockoutConsensusTest,
                         ::testing::Values(std::make_tuple(0.0, false), std::make_tuple(5.0, true),
                                           std::make_tuple(12.0, true)));

TEST(LockoutConsensusTest, AnOffsetThatMovesWithTheVehicleStaysIsolated) {
  // A frozen output while driving at 10 m/s: the innovations agree with no common offset.
  EXPECT_FALSE(firstReadmission(gateWithConsensus(5.0), [](double t) {
                 return Eigen::Vector2d(6.0 + 10.0 * t, 0.0);
               }).has_value());
}

TEST(LockoutGapTest, AnOutageRestartsTheRunOfRejections) {
  ins::InnovationGateParams gate;
  gate.lockout_rejection_count = 3;
  gate.lockout_min_duration_s = 1.0;
  gate.lockout_covariance_growth_ratio = 1.5;
  gate.lockout_max_gap_s = 2.0;
  ins::ErrorStateEkf ekf(ins::ProcessNoise{}, gate);
  const auto fuse = [&](double t, double position_variance) {
    CovarianceMatrix p = CovarianceMatrix::Identity() * 1e-6;
    p(0, 0) = p(1, 1) = position_variance;
    ekf.setCovariance(p);
    InsState state = genericState();
    return ekf.update(horizontalFix({8.0, 0.0}), t, true, state).reason;
  };
  // 8 m against S = 0.26 m²: rejected, with a steady covariance for 1.9 s (no growth).
  for (int k = 0; k < 20; ++k) EXPECT_EQ(fuse(0.1 * k, 0.01), DecisionReason::kRejectedChi2);
  // A 10 s outage, during which the covariance grew past the ratio: the first fixes after it
  // start a new run (its own minimum duration), not the continuation of the one before.
  EXPECT_EQ(fuse(12.0, 0.1), DecisionReason::kRejectedChi2);
  EXPECT_EQ(fuse(12.1, 0.1), DecisionReason::kRejectedChi2);
  EXPECT_EQ(fuse(12.2, 0.1), DecisionReason::kRejectedChi2);
  EXPECT_EQ(fuse(13.3, 0.1), DecisionReason::kReadmittedAfterLockout);
}

}  // namespace ins_ndt_fdie
