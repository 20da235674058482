/** @brief NoiseScaleEstimator: the median-NIS target, learnt from every epoch or from gated ones.
 */
#include <gtest/gtest.h>

#include "chi2.h"
#include "noise_scale_estimator.h"

#include <cmath>
#include <random>

namespace ins_ndt_fdie {
namespace {

ins::Measurement::Vector scalar(double value) {
  ins::Measurement::Vector v(1);
  v(0) = value;
  return v;
}

ins::Measurement::Noise scalarNoise(double value) {
  ins::Measurement::Noise n(1, 1);
  n(0, 0) = value;
  return n;
}

/** Known answer: 1-D epochs with H P H^T = 0, R = 1 and nu² = k x target give s = k. */
class NoiseScaleTargetTest : public ::testing::TestWithParam<double> {};

TEST_P(NoiseScaleTargetTest, TheScaleMakesTheMedianNisTheTruncatedChiSquareMedian) {
  const double gate_probability = GetParam();
  const double target = ins::chi2Quantile(0.5 * gate_probability, 1);
  const double true_scale = 9.0;
  ins::NoiseScaleParams params;
  params.window_epochs = 11;
  ins::NoiseScaleEstimator estimator(params);
  for (int k = 0; k < 11; ++k) {  // nu² from 0.2 to 1.8 x (true_scale x target), median 1 x
    const double nu2 = true_scale * target * (0.2 + 0.16 * k);
    estimator.add(scalar(std::sqrt(nu2)), scalarNoise(0.0), scalarNoise(1.0), gate_probability);
  }
  EXPECT_NEAR(estimator.scale(), true_scale, 1e-6 * true_scale);
}

INSTANTIATE_TEST_SUITE_P(GateProbabilities, NoiseScaleTargetTest,
                         ::testing::Values(1.0, 0.99, 0.95));

TEST(NoiseScaleEstimatorTest, LearningFromGatedEpochsConvergesToTheTrueScale) {
  // A receiver 25 x overconfident in variance; each epoch is tested against the current scale
  // (99 % gate) and only the passing ones are learnt, with the truncated target. Starting from
  // 1 (most epochs rejected), the estimate climbs to the true scale.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  const double true_scale = 25.0, gate_probability = 0.99;
  const double threshold = ins::chi2Quantile(gate_probability, 1);
  const double hpht = 0.01, r = 0.04;
  ins::NoiseScaleParams params;
  params.window_epochs = 100;
  ins::NoiseScaleEstimator estimator(params);
  for (int k = 0; k < 1500; ++k) {
    const double nu = std::sqrt(hpht + true_scale * r) * normal(rng);
    const double nis = nu * nu / (hpht + estimator.scale() * r);
    if (nis <= threshold)
      estimator.add(scalar(nu), scalarNoise(hpht), scalarNoise(r), gate_probability);
  }
  std::printf("[ measured ] scale learnt from gate-passed epochs: %.1f (true %.0f)\n",
              estimator.scale(), true_scale);
  EXPECT_GT(estimator.scale(), 0.7 * true_scale);
  EXPECT_LT(estimator.scale(), 1.4 * true_scale);
}

TEST(NoiseScaleEstimatorTest, TheFirstEpochIsJudgedByItsOwnInnovation) {
  // Known answer: one 1-D epoch, H P H^T = 0, R = 1, nu = 3: the scale that makes its NIS the
  // chi²(1) median is 9 / median; the window itself stays empty (scale 1 until min_epochs).
  const ins::NoiseScaleEstimator estimator;
  const double s = estimator.scaleIncluding(scalar(3.0), scalarNoise(0.0), scalarNoise(1.0));
  EXPECT_NEAR(s, 9.0 / ins::chi2Quantile(0.5, 1), 1e-6 * s);
  EXPECT_EQ(estimator.epochs(), 0u);
  EXPECT_EQ(estimator.scale(), 1.0);
}

TEST(NoiseScaleEstimatorTest, NonFiniteEpochsAreSkipped) {
  ins::NoiseScaleParams params;
  params.min_epochs = 1;
  ins::NoiseScaleEstimator estimator(params);
  estimator.add(scalar(NAN), scalarNoise(0.0), scalarNoise(1.0), 0.99);
  EXPECT_EQ(estimator.epochs(), 0u);
  EXPECT_EQ(estimator.scale(), 1.0);
}

}  // namespace
}  // namespace ins_ndt_fdie
