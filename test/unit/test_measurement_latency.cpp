/**
 * @brief LatencyEstimator: the delay of a velocity or speed signal behind the IMU, from the
 * signal's changes against the propagated velocity track (known answers on analytic motion).
 */
#include "measurement_latency.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ins_ndt_fdie::ins {
namespace {

constexpr double kPi = 3.14159265358979323846;

/** A car accelerating and braking (+-1.5 m/s², period 12 s) while weaving east (period 17 s). */
Eigen::Vector3d velocityNed(double t) {
  const double wn = 2.0 * kPi / 12.0, we = 2.0 * kPi / 17.0;
  return {10.0 + 1.5 / wn * std::sin(wn * t), 1.0 / we * std::cos(we * t), 0.0};
}

struct LatencyCase {
  double latency_s;
  double rate_hz;  ///< of the measurement
  bool speed;      ///< a speed along the direction of travel, else the 2-D horizontal velocity
};

class LatencyEstimatorTest : public ::testing::TestWithParam<LatencyCase> {};

/** Feeds 60 s of a 100 Hz track plus the late measurements with 0.05 m/s noise (an accelerometer
 *  bias of 0.02 m/s² in the track); returns the estimator. */
LatencyEstimator estimateOn(const LatencyCase& c, bool moving_speed_changes) {
  LatencyEstimatorParams params;
  PropagatedVelocityTrack track(params.window_s + 5.0);
  LatencyEstimator estimator(params, 0.0);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  const Eigen::Vector3d bias(0.02, -0.01, 0.0);
  const auto velocity = [&](double t) {
    return moving_speed_changes ? velocityNed(t) : Eigen::Vector3d(10.0, 1.0, 0.0);
  };
  const int measurement_every = static_cast<int>(std::lround(100.0 / c.rate_hz));
  for (int k = 1; k <= 6000; ++k) {
    const double t = 0.01 * k;
    track.add(t, velocity(t) - velocity(t - 0.01) + bias * 0.01);
    if (k % measurement_every != 0 || t < 1.0) continue;
    const Eigen::Vector3d late = velocity(t - c.latency_s);
    if (c.speed) {
      const Eigen::Vector3d direction = velocity(t).normalized();
      estimator.add(t, Eigen::VectorXd::Constant(1, late.norm() + noise(rng)),
                    direction.transpose(), track);
    } else {
      const Eigen::Vector2d measured(late.x() + noise(rng), late.y() + noise(rng));
      estimator.add(t, measured, Eigen::Matrix<double, 2, 3>::Identity(), track);
    }
  }
  return estimator;
}

TEST_P(LatencyEstimatorTest, FindsTheDelayOfTheSignal) {
  const LatencyEstimator estimator = estimateOn(GetParam(), true);
  EXPECT_GT(estimator.adoptions(), 0);
  EXPECT_NEAR(estimator.latency_s(), GetParam().latency_s, 0.025);  // 0.10 for 0.08 at 10 Hz
  EXPECT_LT(estimator.sigma_s(), 0.02);
}

TEST_P(LatencyEstimatorTest, WithoutChangesOfAccelerationNothingIsAdopted) {
  // At constant velocity every latency explains the signal: the estimate keeps its start.
  const LatencyEstimator estimator = estimateOn(GetParam(), false);
  EXPECT_EQ(estimator.adoptions(), 0);
  EXPECT_EQ(estimator.latency_s(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(DelaysAndSignals, LatencyEstimatorTest,
                         ::testing::Values(LatencyCase{0.0, 10.0, true},
                                           LatencyCase{0.08, 10.0, true},
                                           LatencyCase{0.3, 1.0, false},
                                           LatencyCase{0.0, 1.0, false}));

TEST(PropagatedVelocityTrackTest, ChangeIsTheSumOfTheIncrementsBetween) {
  PropagatedVelocityTrack track(10.0);
  for (int k = 1; k <= 100; ++k) track.add(0.1 * k, Eigen::Vector3d(0.1, 0.0, -0.2));
  const std::optional<Eigen::Vector3d> change = track.change(2.0, 3.05);
  ASSERT_TRUE(change.has_value());
  EXPECT_NEAR(change->x(), 1.05, 1e-12);
  EXPECT_NEAR(change->z(), -2.1, 1e-12);
  EXPECT_FALSE(track.change(0.05, 1.0).has_value());  // before the first step
  EXPECT_FALSE(track.change(9.0, 10.5).has_value());  // after the last
}

}  // namespace
}  // namespace ins_ndt_fdie::ins
