/** @brief Consistency inflation: the overbound factor of synthetic separations with a known
 * overconfidence, its sampling and window, and its effect on the evaluator's levels. */
#include "consistency_inflation.h"
#include "integrity_evaluator.h"
#include "protection_levels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace ins_ndt_fdie;
using namespace ins_ndt_fdie::integrity;

namespace {

constexpr double kMedianOfAbsGaussian = 0.6744897501960817;  // Q2(0.5)

NavState stateAt(double t, double east_m, double north_m, double sigma_m) {
  NavState s;
  s.t = t;
  s.position_enu_m = Eigen::Vector3d(east_m, north_m, 0.0);
  s.covariance = Eigen::Matrix<double, 9, 9>::Identity() * sigma_m * sigma_m;
  s.covariance(8, 8) = 1e-6;
  return s;
}

}  // namespace

TEST(OverboundFactor, EqualSamplesAreFittedAtTheCore) {
  // every |z| = 3 x the median of |N(0,1)|: the 50 % level needs lambda = 3, the higher levels
  // (larger Gaussian quantiles) less
  EXPECT_NEAR(overboundFactor(std::vector<double>(100, 3.0 * kMedianOfAbsGaussian)), 3.0, 1e-9);
  EXPECT_EQ(overboundFactor(std::vector<double>(100, 0.1)), 1.0);  // never below 1
  EXPECT_EQ(overboundFactor(std::vector<double>(9, 50.0)), 1.0);   // no level resolved (< 10)
}

TEST(OverboundFactor, AHeavyTailIsFittedAtTheTail) {
  // 94 samples of |N(0,1)|'s median, 6 of 10: the 95 % quantile is a 10, the lower ones are
  // consistent, the 99 % level is not resolved (1 sample above it)
  std::vector<double> z(94, kMedianOfAbsGaussian);
  z.insert(z.end(), 6, 10.0);
  EXPECT_NEAR(overboundFactor(z), 10.0 / 1.959963984540054, 1e-6);
}

/** True overconfidence lambda: separations |N(0, lambda^2)| in units of the claimed sigma. */
class KnownOverconfidence : public ::testing::TestWithParam<double> {};

TEST_P(KnownOverconfidence, TheFactorRecoversIt) {
  const double lambda = GetParam();
  ConsistencyParams params;
  params.window_s = 1000.0;
  ConsistencyInflation inflation(params);
  std::mt19937_64 rng(20240601);
  std::normal_distribution<double> gauss(0.0, lambda);
  for (int k = 0; k < 10000; ++k) inflation.add(0.1 * k, std::abs(gauss(rng)));
  EXPECT_EQ(inflation.samples(), 1000u);  // one per second over the window
  EXPECT_TRUE(inflation.estimated());
  EXPECT_GE(inflation.factor(), std::max(1.0, 0.95 * lambda));
  EXPECT_LE(inflation.factor(), std::max(1.0, lambda) * 1.12);
}

INSTANTIATE_TEST_SUITE_P(Lambda, KnownOverconfidence, ::testing::Values(0.5, 1.0, 2.0, 3.0, 10.0));

TEST(ConsistencyInflation, NotEstimatedBelowMinSamplesAndTheWindowForgets) {
  ConsistencyParams params;
  params.window_s = 30.0;
  params.min_samples = 20;
  ConsistencyInflation inflation(params);
  for (int k = 0; k < 19; ++k) inflation.add(k, 5.0);
  EXPECT_FALSE(inflation.estimated());
  EXPECT_EQ(inflation.factor(), 1.0);
  inflation.add(19.0, 5.0);
  inflation.add(19.5, 5.0);  // within the sample interval: skipped
  inflation.add(20.0, std::nan(""));
  inflation.add(20.0, -1.0);
  EXPECT_EQ(inflation.samples(), 20u);
  EXPECT_NEAR(inflation.factor(), 5.0 / kMedianOfAbsGaussian, 1e-9);
  for (int k = 20; k < 60; ++k) inflation.add(k, kMedianOfAbsGaussian);  // consistent again
  EXPECT_EQ(inflation.samples(), 31u);
  EXPECT_NEAR(inflation.factor(), 1.0, 1e-9);
  EXPECT_THROW(ConsistencyInflation(ConsistencyParams{0.0, 1.0, 20, 10.0}), std::invalid_argument);
}

TEST(EvaluatorConsistency, OverconfidentSeparationsScaleTheLevels) {
  // primary sigma 0.1 m, sub-filter 0.2 m: sigma_d = sqrt(0.04 - 0.01) = 0.173 m. The
  // sub-filter's east offset alternates so that |d| / sigma_d is 4 x the median of |N(0,1)|
  // in every sample: the filters are 4x overconfident.
  IntegrityMonitorParams params;
  params.alert_limits = "freeway";
  IntegrityEvaluator evaluator(params);
  IntegrityMonitorParams plain = params;
  plain.consistency_inflation = false;
  IntegrityEvaluator reference(plain);
  const double sigma_d = std::sqrt(0.2 * 0.2 - 0.1 * 0.1);
  const double offset = 4.0 * kMedianOfAbsGaussian * sigma_d;
  IntegrityStatus s, r;
  for (int k = 0; k < 300; ++k) {
    const double t = 0.1 * k;
    const NavState primary = stateAt(t, 0.0, 0.0, 0.1);
    const NavState sub = stateAt(t, k % 2 ? offset : -offset, 0.0, 0.2);
    s = evaluator.evaluate(primary, {sub});
    r = reference.evaluate(primary, {sub});
    if (k < 190) {  // the 20th sample is taken at 19 s
      EXPECT_EQ(s.reason, "consistency_not_estimated") << k;
    }
  }
  // heading 0: east is longitudinal. Its factor is 4; the lateral and vertical separations
  // are 0 (factor 1)
  EXPECT_NEAR(evaluator.inflation()[kLongitudinal], 4.0, 1e-6);
  EXPECT_EQ(evaluator.inflation()[kLateral], 1.0);
  EXPECT_NEAR(s.longitudinal_protection_level_m, 4.0 * r.longitudinal_protection_level_m, 1e-9);
  EXPECT_NEAR(s.lateral_protection_level_m, r.lateral_protection_level_m, 1e-12);
  // the uninflated test fails (4 x 0.674 = 2.7 sigma_d is below K_fa = 4.4: not detected
  // either way), the inflated level bounds what the separations say the error is
  EXPECT_FALSE(s.fault_detected);
  EXPECT_EQ(s.reason, "pl_exceeds_al");
}

TEST(EvaluatorConsistency, AGnssLockOutAlertsWithTheLevelsKept) {
  IntegrityMonitorParams params;
  params.consistency_inflation = false;
  params.alert_limits = "freeway";
  IntegrityEvaluator evaluator(params);
  const IntegrityStatus ok =
      evaluator.evaluate(stateAt(1.0, 0, 0, 0.01), {stateAt(1.0, 0.01, 0, 0.02)}, false);
  EXPECT_TRUE(ok.available) << ok.reason;
  const IntegrityStatus locked =
      evaluator.evaluate(stateAt(1.1, 0, 0, 0.01), {stateAt(1.1, 0.01, 0, 0.02)}, true);
  EXPECT_FALSE(locked.available);
  EXPECT_TRUE(locked.alert());
  EXPECT_EQ(locked.reason, "gnss_locked_out");
  EXPECT_NEAR(locked.lateral_protection_level_m, ok.lateral_protection_level_m, 1e-12);
  EXPECT_EQ(evaluator.skips().at("gnss_locked_out"), 1u);
}
