/** @brief Unit tests of the chi-square quantiles, the innovation gate and its lock-out guard. */
#include "ins_filter_test_support.h"

#include <chi2.h>
#include <error_dynamics.h>
#include <error_state_ekf.h>
#include <measurement_models.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace ins_ndt_fdie {
namespace {

using namespace ins_ndt_fdie::ins_test;
using ins::CovarianceMatrix;

/** A row of a standard chi-square table: P(X <= x) = p for `dof` degrees of freedom. */
struct Chi2TableRow {
  double p;
  int dof;
  double x;
};

class Chi2TableTest : public ::testing::TestWithParam<Chi2TableRow> {};

TEST_P(Chi2TableTest, QuantileAndCdfMatchTheTable) {
  const Chi2TableRow row = GetParam();
  EXPECT_NEAR(ins::chi2Quantile(row.p, row.dof), row.x, 2e-6 * row.x) << row.p << " " << row.dof;
  EXPECT_NEAR(ins::chi2Cdf(row.x, row.dof), row.p, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(
    Chi2Test, Chi2TableTest,
    ::testing::Values(Chi2TableRow{0.95, 1, 3.841459}, Chi2TableRow{0.99, 1, 6.634897},
                      Chi2TableRow{0.95, 2, 5.991465}, Chi2TableRow{0.99, 2, 9.210340},
                      Chi2TableRow{0.95, 3, 7.814728}, Chi2TableRow{0.99, 3, 11.344867},
                      Chi2TableRow{0.999, 3, 16.266236}, Chi2TableRow{0.90, 4, 7.779440},
                      Chi2TableRow{0.95, 6, 12.591587}, Chi2TableRow{0.999, 6, 22.457744},
                      Chi2TableRow{0.5, 2, 1.386294}, Chi2TableRow{0.01, 5, 0.554298}));

/** A 1-D position measurement of the first error state with R = 1 (gate tests). */
ins::Measurement measurement(double innovation) {
  ins::Measurement m(ins::UpdateKind::kGnssPosition, 1);
  m.innovation(0) = innovation;
  m.jacobian(0, 0) = 1.0;
  m.noise_covariance(0, 0) = 1.0;
  return m;
}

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
    if (d.reason == ins::DecisionReason::kReadmittedAfterLockout)
      first_readmission = k;
    else
      EXPECT_EQ(d.reason, ins::DecisionReason::kRejectedChi2) << k;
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

}  // namespace
}  // namespace ins_ndt_fdie
