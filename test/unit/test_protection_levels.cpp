/** @brief Protection levels: Gaussian quantiles, closed-form levels, solution separation, bad
 * input. */
#include "integrity_evaluator.h"
#include "protection_levels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace ins_ndt_fdie;
using namespace ins_ndt_fdie::integrity;

namespace {

constexpr double kDeg = M_PI / 180.0;

/** Covariance with std sigma_lon along the heading, sigma_lat across, sigma_up, sigma_heading. */
Eigen::Matrix4d alongAcross(double heading_rad, double sigma_lon, double sigma_lat, double sigma_up,
                            double sigma_heading) {
  Eigen::Matrix2d r;
  r << std::cos(heading_rad), -std::sin(heading_rad), std::sin(heading_rad), std::cos(heading_rad);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p.topLeftCorner<2, 2>() =
      r * Eigen::Vector2d(sigma_lon * sigma_lon, sigma_lat * sigma_lat).asDiagonal() *
      r.transpose();
  p(2, 2) = sigma_up * sigma_up;
  p(3, 3) = sigma_heading * sigma_heading;
  return p;
}

PoseEstimate estimate(const Eigen::Vector3d& position, double heading_rad,
                      const Eigen::Matrix4d& covariance) {
  PoseEstimate e;
  e.position_enu_m = position;
  e.heading_rad = heading_rad;
  e.covariance = covariance;
  return e;
}

NavState navState(double t, const Eigen::Vector3d& position, double heading_rad, double sigma) {
  NavState s;
  s.t = t;
  s.position_enu_m = position;
  s.attitude = Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ());
  s.covariance = Eigen::Matrix<double, 9, 9>::Identity() * sigma * sigma;
  s.covariance(8, 8) = std::pow(0.1 * kDeg, 2);
  return s;
}

}  // namespace

struct QuantileCase {
  double tail;
  double k;  ///< tabulated two-sided Gaussian quantile
};
class TwoSidedQuantile : public ::testing::TestWithParam<QuantileCase> {};

TEST_P(TwoSidedQuantile, MatchesTheTable) {
  EXPECT_NEAR(twoSidedGaussianQuantile(GetParam().tail), GetParam().k, 1e-8);
  EXPECT_NEAR(std::erfc(GetParam().k / std::sqrt(2.0)), GetParam().tail, GetParam().tail * 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Table, TwoSidedQuantile,
                         ::testing::Values(QuantileCase{0.05, 1.959963985},
                                           QuantileCase{1e-3, 3.290526731},
                                           QuantileCase{1e-7, 5.326723886},
                                           QuantileCase{1e-9, 6.109410204}));

class GaussianLevels : public ::testing::TestWithParam<double> {};

/** No sub-filter: PL = K sigma along each axis of a 2-D Gaussian whose ellipse is aligned
 *  with the heading (sigma 2 m along, 0.5 m across), whatever the heading. */
TEST_P(GaussianLevels, EqualTheClosedFormOfA2dGaussian) {
  const double heading = GetParam() * kDeg;
  const SolutionSeparation ss({1e-7, 1e-5}, {});
  const PoseEstimate x0 =
      estimate(Eigen::Vector3d(3, 4, 5), heading, alongAcross(heading, 2.0, 0.5, 0.6, 0.01));
  const ProtectionLevels pl = ss.compute(x0, {});
  const double k = 5.326723886;  // P(|z| > k) = 1e-7
  EXPECT_NEAR(pl.level[kLongitudinal], 2.0 * k, 1e-7);
  EXPECT_NEAR(pl.level[kLateral], 0.5 * k, 1e-7);
  EXPECT_NEAR(pl.level[kVertical], 0.6 * k, 1e-7);
  EXPECT_NEAR(pl.level[kHeading], 0.01 * k, 1e-9);
  // The probability of an error beyond the lateral level is the integrity risk.
  EXPECT_NEAR(std::erfc(pl.level[kLateral] / 0.5 / std::sqrt(2.0)), 1e-7, 1e-12);
  EXPECT_FALSE(pl.faultDetected());
}

INSTANTIATE_TEST_SUITE_P(Headings_deg, GaussianLevels, ::testing::Values(0.0, 30.0, 90.0, -135.0));

class Separation : public ::testing::Test {
 protected:
  // heading 0: longitudinal = east, lateral = north
  const Eigen::Matrix4d p0 = alongAcross(0.0, 0.1, 0.1, 0.2, 0.01);
  const Eigen::Matrix4d p1 = alongAcross(0.0, 0.3, 0.3, 0.4, 0.02);
  const SolutionSeparation ss{{1e-7, 1e-5}, {1e-3}};
  double kff() const { return twoSidedGaussianQuantile(0.5e-7); }
  double kfa() const { return twoSidedGaussianQuantile(1e-5); }
  double kmd() const { return twoSidedGaussianQuantile(0.5e-7 / 1e-3); }
};

TEST_F(Separation, FaultFreeLevelsAreTheClosedForm) {
  const PoseEstimate x0 = estimate(Eigen::Vector3d::Zero(), 0.0, p0);
  const PoseEstimate x1 = estimate(Eigen::Vector3d(0.05, 0.1, -0.1), 0.0, p1);
  const ProtectionLevels pl = ss.compute(x0, {x1});
  const double threshold_lat = kfa() * std::sqrt(0.09 - 0.01);
  EXPECT_NEAR(pl.level[kLateral], std::max(kff() * 0.1, threshold_lat + kmd() * 0.3), 1e-9);
  EXPECT_NEAR(pl.level[kVertical], kfa() * std::sqrt(0.16 - 0.04) + kmd() * 0.4, 1e-9);
  EXPECT_NEAR(pl.fault_free_level[kLateral], kff() * 0.1, 1e-9);
  EXPECT_FALSE(pl.faultDetected());
  EXPECT_NEAR(pl.largest_test_ratio, 0.1 / threshold_lat, 1e-9);
}

TEST_F(Separation, AFaultThePrimaryHidesIsDetectedOnItsAxisOnly) {
  // A LiDAR fault pulls the primary 3 m north (lateral); the sub-filter without LiDAR is at the
  // truth.
  const PoseEstimate x0 = estimate(Eigen::Vector3d(0.0, 3.0, 0.0), 0.0, p0);
  const PoseEstimate x1 = estimate(Eigen::Vector3d::Zero(), 0.0, p1);
  const ProtectionLevels pl = ss.compute(x0, {x1});
  EXPECT_TRUE(pl.faultDetected());
  EXPECT_EQ(pl.detecting_sub_filter, 0);
  EXPECT_TRUE(pl.separation_exceeded[kLateral]);
  EXPECT_FALSE(pl.separation_exceeded[kLongitudinal]);
  EXPECT_FALSE(pl.separation_exceeded[kVertical]);
  EXPECT_NEAR(pl.largest_test_ratio, 3.0 / (kfa() * std::sqrt(0.08)), 1e-9);
}

TEST_F(Separation, TheFaultySubFilterAmongTwoIsNamed) {
  const SolutionSeparation two({1e-7, 1e-5}, {1e-3, 1e-4});
  const PoseEstimate x0 = estimate(Eigen::Vector3d::Zero(), 0.0, p0);
  const PoseEstimate good = estimate(Eigen::Vector3d(0.1, 0.0, 0.0), 0.0, p1);
  const PoseEstimate bad = estimate(Eigen::Vector3d(0.0, 0.0, 8.0), 0.0, p1);
  const ProtectionLevels pl = two.compute(x0, {good, bad});
  EXPECT_EQ(pl.detecting_sub_filter, 1);
  EXPECT_TRUE(pl.separation_exceeded[kVertical]);
  EXPECT_FALSE(pl.separation_exceeded[kLateral]);
}

TEST_F(Separation, HeadingSeparationIsWrapped) {
  const PoseEstimate x0 = estimate(Eigen::Vector3d::Zero(), M_PI - 0.001, p0);
  const PoseEstimate x1 = estimate(Eigen::Vector3d::Zero(), -M_PI + 0.001, p1);
  EXPECT_FALSE(ss.compute(x0, {x1}).separation_exceeded[kHeading]);  // 0.002 rad apart
}

TEST_F(Separation, ANotNestedSubFilterUsesTheIndependentSeparationVariance) {
  const PoseEstimate x0 = estimate(Eigen::Vector3d::Zero(), 0.0, p1);  // primary less certain
  const PoseEstimate x1 = estimate(Eigen::Vector3d::Zero(), 0.0, p0);
  const ProtectionLevels pl = ss.compute(x0, {x1});
  EXPECT_NEAR(pl.level[kLateral],
              std::max(kff() * 0.3, kfa() * std::sqrt(0.09 + 0.01) + kmd() * 0.1), 1e-9);
}

TEST(SolutionSeparationInput, RisksOutOfRangeAndSizeMismatchThrow) {
  EXPECT_THROW(SolutionSeparation({0.0, 1e-5}, {}), std::invalid_argument);
  EXPECT_THROW(SolutionSeparation({1e-7, 1.5}, {}), std::invalid_argument);
  EXPECT_THROW(SolutionSeparation({1e-7, 1e-5}, {0.0}), std::invalid_argument);
  const SolutionSeparation ss({1e-7, 1e-5}, {1e-3});
  EXPECT_THROW(ss.compute(PoseEstimate{}, {}), std::invalid_argument);
  EXPECT_THROW(twoSidedGaussianQuantile(std::nan("")), std::invalid_argument);
}

struct BadCovariance {
  std::string name;
  int row, col;
  double value;
  bool symmetric;  ///< also set (col, row)
  std::string reason;
};
class EvaluatorBadInput : public ::testing::TestWithParam<BadCovariance> {};

TEST_P(EvaluatorBadInput, IsCountedAndTheEpochUnavailable) {
  IntegrityMonitorParams params;
  IntegrityEvaluator evaluator(params);
  NavState primary = navState(1.0, Eigen::Vector3d::Zero(), 0.0, 0.02);
  primary.covariance(GetParam().row, GetParam().col) = GetParam().value;
  if (GetParam().symmetric) primary.covariance(GetParam().col, GetParam().row) = GetParam().value;
  const NavState sub = navState(1.0, Eigen::Vector3d::Zero(), 0.0, 0.05);
  const IntegrityStatus bad_primary = evaluator.evaluate(primary, {sub});
  EXPECT_FALSE(bad_primary.available);
  EXPECT_TRUE(bad_primary.alert());
  EXPECT_EQ(bad_primary.reason, "primary_covariance_" + GetParam().reason);
  const IntegrityStatus bad_sub =
      evaluator.evaluate(navState(1.0, Eigen::Vector3d::Zero(), 0.0, 0.02), {primary});
  EXPECT_EQ(bad_sub.reason, "sub_filter_covariance_" + GetParam().reason + ":ins_gnss_fi");
  EXPECT_EQ(evaluator.skips().at(bad_primary.reason), 1u);
  EXPECT_EQ(evaluator.skips().at(bad_sub.reason), 1u);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, EvaluatorBadInput,
    ::testing::Values(BadCovariance{"nan", 0, 0, std::numeric_limits<double>::quiet_NaN(), true,
                                    "not_finite"},
                      BadCovariance{"unknown", 1, 1, -1.0, true, "not_positive_definite"},
                      BadCovariance{"indefinite", 2, 8, 1.0, true, "not_positive_definite"},
                      BadCovariance{"asymmetric", 0, 1, 1e-3, false, "not_symmetric"}),
    [](const auto& info) { return info.param.name; });

TEST(Evaluator, AMissingSubFilterEpochIsUnavailable) {
  IntegrityEvaluator evaluator(IntegrityMonitorParams{});
  const IntegrityStatus s =
      evaluator.evaluate(navState(1.0, Eigen::Vector3d::Zero(), 0.0, 0.02), {std::nullopt});
  EXPECT_FALSE(s.available);
  EXPECT_EQ(s.reason, "sub_filter_missing:ins_gnss_fi");
}

TEST(Evaluator, LevelsAgainstTheAlertLimitSets) {
  IntegrityMonitorParams params;
  params.lidar_excluded_solution = "";  // fault-free level only: K(1e-7) sigma
  for (const std::string set : {"local_street", "freeway"}) {
    params.alert_limits = set;
    IntegrityEvaluator evaluator(params);
    const AlertLimits al = alertLimitsByName(set);
    const double k = 5.326723886;
    // sigma just below and above lateral AL / k
    const IntegrityStatus within = evaluator.evaluate(
        navState(1.0, Eigen::Vector3d::Zero(), 0.3, 0.99 * al.lateral_m / k), {});
    EXPECT_TRUE(within.available) << set << " " << within.lateral_protection_level_m;
    EXPECT_FALSE(within.alert());
    EXPECT_EQ(within.reason, "ok");
    const IntegrityStatus beyond = evaluator.evaluate(
        navState(1.0, Eigen::Vector3d::Zero(), 0.3, 1.01 * al.lateral_m / k), {});
    EXPECT_FALSE(beyond.available) << set;
    EXPECT_TRUE(beyond.alert());
    EXPECT_EQ(beyond.reason, "pl_exceeds_al");
    EXPECT_NEAR(
        beyond.horizontal_protection_level_m,
        std::hypot(beyond.lateral_protection_level_m, beyond.longitudinal_protection_level_m),
        1e-12);
  }
  EXPECT_EQ(alertLimitsByName("freeway").longitudinal_m, 1.40);
  EXPECT_EQ(alertLimitsByName("local_street").lateral_m, 0.29);
  EXPECT_THROW(alertLimitsByName("highway"), std::invalid_argument);
}

TEST(Evaluator, ADetectedFaultRaisesBothAlerts) {
  IntegrityEvaluator evaluator(IntegrityMonitorParams{});
  const IntegrityStatus s =
      evaluator.evaluate(navState(1.0, Eigen::Vector3d(0, 0, 0), 0.0, 0.01),
                         {navState(1.0, Eigen::Vector3d(5, 0, 0), 0.0, 0.02)});
  EXPECT_TRUE(s.fault_detected);
  EXPECT_EQ(s.detected_by, "ins_gnss_fi");
  EXPECT_TRUE(s.horizontal_alert);
  EXPECT_TRUE(s.vertical_alert);
  EXPECT_EQ(s.reason, "fault_detected");
}
