/** @brief Unit tests of the odometry FDE and the integrity levels of its output. */
#include "fdie_test_support.h"

#include <gtest/gtest.h>

namespace ins_ndt_fdie::fdie {
namespace {

using namespace fdie_test;

/** INS/GNSS state: position std 0.2, 0.2, 0.3 m, velocity 0.1 m/s, attitude 0.01 rad (yaw 0.02). */
NavState insState() {
  NavState s;
  s.t = 1.0;
  s.position_enu_m = Eigen::Vector3d(100.0, 200.0, 10.0);
  s.velocity_enu_mps = Eigen::Vector3d(8.0, 5.0, 0.0);
  s.attitude = Eigen::Quaterniond(rotationRpy(0.5, -1.0, 30.0));
  Eigen::Matrix<double, 9, 1> var;
  var << 0.04, 0.04, 0.09, 0.01, 0.01, 0.01, 1e-4, 1e-4, 4e-4;
  s.covariance = var.asDiagonal();
  return s;
}

/** A healthy NDT result at the INS pose moved by `shift` (m) and turned by `yaw_deg` about Up;
 *  position std 0.02 m, attitude 0.001 rad. */
ScanMatch ndtResult(const Eigen::Vector3d& shift, double yaw_deg = 0.0) {
  const NavState ins = insState();
  ScanMatch m;
  m.t = 1.0;
  m.body_in_map = Eigen::Isometry3d::Identity();
  m.body_in_map.translation() = ins.position_enu_m + shift;
  m.body_in_map.linear() =
      Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) * ins.attitude.toRotationMatrix();
  m.matched = m.converged = true;
  m.reason = "converged";
  m.nvtl = 1.0;
  Vector6d var;
  var << 4e-4, 4e-4, 4e-4, 1e-6, 1e-6, 1e-6;
  m.covariance = var.asDiagonal();
  return m;
}

TEST(OdometryFde, ThresholdIsTheChiSquareQuantileOfSixDof) {
  EXPECT_NEAR(OdometryFde().testThreshold(), 22.4577, 1e-4);  // tables: 22.458
  OdometryFdeParams p;
  p.false_alarm_probability = 0.01;
  EXPECT_NEAR(OdometryFde(p).testThreshold(), 16.8119, 1e-4);
}

TEST(OdometryFde, ConsistentNdtIsChosenWithItsCovarianceAndProtectionLevels) {
  const OdometryFde fde;
  const ScanMatch ndt = ndtResult(Eigen::Vector3d(0.1, 0.0, 0.0));
  const auto r = fde.evaluate(insState(), ndt);
  EXPECT_EQ(r.choice, FdeChoice::kInsGnssLidar);
  EXPECT_EQ(r.reason, "ndt_consistent");
  EXPECT_EQ(r.ndt_health, "ok");
  ASSERT_TRUE(r.test_performed);
  EXPECT_NEAR(r.test_statistic, 0.01 / 0.0404, 1e-12);
  EXPECT_TRUE(r.solution.position_enu_m.isApprox(ndt.body_in_map.translation()));
  EXPECT_TRUE(r.solution.attitude.toRotationMatrix().isApprox(ndt.body_in_map.linear(), 1e-12));
  EXPECT_DOUBLE_EQ(r.solution.covariance(0, 0), 4e-4);  // NDT position
  EXPECT_DOUBLE_EQ(r.solution.covariance(3, 3), 0.01);  // INS velocity
  EXPECT_DOUBLE_EQ(r.solution.covariance(8, 8), 1e-6);  // NDT attitude
  ASSERT_TRUE(r.integrity.available) << r.integrity.reason;
  EXPECT_EQ(r.integrity.solution, "ins_gnss_lidar");
  EXPECT_NEAR(r.integrity.horizontal_protection_level_m, 6.0 * 0.02, 1e-12);
  EXPECT_NEAR(r.integrity.vertical_protection_level_m, 5.33 * 0.02, 1e-12);
  EXPECT_FALSE(r.integrity.alert());
}

TEST(OdometryFde, OfTwoConsistentSolutionsTheOneWithTheSmallerHorizontalVarianceIsOutput) {
  ScanMatch ndt = ndtResult(Eigen::Vector3d(0.1, 0.0, 0.0));
  ndt.covariance.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * 0.09;  // 0.3 m > INS 0.2 m
  auto r = OdometryFde().evaluate(insState(), ndt);
  EXPECT_EQ(r.choice, FdeChoice::kInsGnss);
  EXPECT_EQ(r.reason, "ins_more_accurate");
  EXPECT_TRUE(r.ndt_accepted);  // consistent: not excluded, fed back
  EXPECT_NEAR(r.test_statistic, 0.01 / 0.13, 1e-12);
  EXPECT_NE(r.detail.find("horizontal std ins 0.283 m, ndt 0.424 m"), std::string::npos)
      << r.detail;
  OdometryFdeParams p;
  p.choose = "ndt_when_consistent";
  r = OdometryFde(p).evaluate(insState(), ndt);
  EXPECT_EQ(r.choice, FdeChoice::kInsGnssLidar);
  EXPECT_EQ(r.reason, "ndt_consistent");
  // The INS/GNSS std modelled twice as large (0.4 m > 0.3 m): the NDT pose; the INS solution
  // itself would keep its own covariance.
  p.choose = "smaller_horizontal_variance";
  p.ins_position_std_scale = 2.0;
  r = OdometryFde(p).evaluate(insState(), ndt);
  EXPECT_EQ(r.reason, "ndt_consistent");
  EXPECT_NEAR(r.test_statistic, 0.01 / (0.16 + 0.09), 1e-12);
  // An excluded NDT pose is not accepted.
  r = OdometryFde().evaluate(insState(), ndtResult(Eigen::Vector3d(3.0, 0.0, 0.0)));
  EXPECT_EQ(r.reason, "mahalanobis_test_failed");
  EXPECT_FALSE(r.ndt_accepted);
}

TEST(OdometryFde, FusedIsTheCovarianceWeightedMeanOfTheTwoPoses) {
  ScanMatch ndt = ndtResult(Eigen::Vector3d(0.1, 0.0, -0.2), 0.4);
  ndt.covariance.topLeftCorner<3, 3>() = Eigen::Vector3d(0.04, 0.04, 0.27).asDiagonal();
  ndt.covariance.bottomRightCorner<3, 3>() = Eigen::Vector3d(1e-4, 1e-4, 4e-4).asDiagonal();
  OdometryFdeParams p;
  p.choose = "fused";
  const auto r = OdometryFde(p).evaluate(insState(), ndt);
  EXPECT_EQ(r.choice, FdeChoice::kInsGnssLidar);
  EXPECT_EQ(r.reason, "fused");
  // Equal East variances: halfway; Up 0.09 against 0.27: a quarter of the way to the NDT.
  const Eigen::Vector3d ins = insState().position_enu_m;
  EXPECT_TRUE(r.solution.position_enu_m.isApprox(ins + Eigen::Vector3d(0.05, 0.0, -0.05), 1e-12));
  EXPECT_NEAR(r.solution.covariance(0, 0), 0.02, 1e-12);
  EXPECT_NEAR(r.solution.covariance(2, 2), 0.09 * 0.27 / 0.36, 1e-12);
  // Yaw: 0.4 deg apart with equal variances (4e-4 rad^2 each): 0.2 deg from the INS.
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(0.2 * kDeg, Eigen::Vector3d::UnitZ()) *
                                   insState().attitude.toRotationMatrix();
  EXPECT_TRUE(r.solution.attitude.toRotationMatrix().isApprox(expected, 1e-9));
}

TEST(OdometryFde, MahalanobisTestDecidesAtTheThreshold) {
  const OdometryFde fde;
  const double combined_up_variance = 0.09 + 4e-4;
  auto r = fde.evaluate(insState(),
                        ndtResult(Eigen::Vector3d(0, 0, std::sqrt(22.0 * combined_up_variance))));
  EXPECT_EQ(r.choice, FdeChoice::kInsGnssLidar);
  EXPECT_NEAR(r.test_statistic, 22.0, 1e-9);
  r = fde.evaluate(insState(),
                   ndtResult(Eigen::Vector3d(0, 0, std::sqrt(23.0 * combined_up_variance))));
  EXPECT_EQ(r.choice, FdeChoice::kInsGnss);
  EXPECT_EQ(r.reason, "mahalanobis_test_failed");
  EXPECT_NEAR(r.test_statistic, 23.0, 1e-9);
  EXPECT_NEAR(r.difference(2), std::sqrt(23.0 * combined_up_variance), 1e-12);
  // The INS/GNSS solution and its protection levels: HPL 6 x 0.2 = 1.2 m > 0.72 m,
  // VPL 5.33 x 0.3 = 1.599 m > 1.47 m.
  EXPECT_TRUE(r.solution.position_enu_m.isApprox(insState().position_enu_m));
  EXPECT_EQ(r.integrity.solution, "ins_gnss");
  EXPECT_NEAR(r.integrity.horizontal_protection_level_m, 1.2, 1e-12);
  EXPECT_NEAR(r.integrity.vertical_protection_level_m, 1.599, 1e-12);
  EXPECT_TRUE(r.integrity.horizontal_alert);
  EXPECT_TRUE(r.integrity.vertical_alert);
}

TEST(OdometryFde, AttitudeDisagreementCountsInTheTest) {
  const OdometryFde fde;
  // 3 deg of yaw: D^2 = (0.05236)^2 / (4e-4 + 1e-6) = 6.837 -> NDT; 10 deg: 75.97 -> INS.
  auto r = fde.evaluate(insState(), ndtResult(Eigen::Vector3d::Zero(), 3.0));
  EXPECT_EQ(r.choice, FdeChoice::kInsGnssLidar);
  EXPECT_NEAR(r.difference(5), 3.0 * kDeg, 1e-12);
  EXPECT_NEAR(r.test_statistic, std::pow(3.0 * kDeg, 2) / 4.01e-4, 1e-9);
  r = fde.evaluate(insState(), ndtResult(Eigen::Vector3d::Zero(), 10.0));
  EXPECT_EQ(r.choice, FdeChoice::kInsGnss);
  EXPECT_NEAR(r.test_statistic, std::pow(10.0 * kDeg, 2) / 4.01e-4, 1e-9);
}

TEST(OdometryFde, StdFloorsWidenTheNdtCovarianceInTheTestAndTheOutput) {
  OdometryFdeParams p;
  p.ndt_position_std_floor_m = 0.1;
  p.ndt_attitude_std_floor_deg = 1.0;
  const OdometryFde fde(p);
  // 1.5 m up: D^2 = 2.25 / (0.09 + 4e-4 + 0.01) = 22.39 -> passes (without the floor 24.89).
  auto r = fde.evaluate(insState(), ndtResult(Eigen::Vector3d(0, 0, 1.5)));
  EXPECT_EQ(r.choice, FdeChoice::kInsGnssLidar);
  EXPECT_NEAR(r.test_statistic, 2.25 / 0.1004, 1e-9);
  EXPECT_NEAR(r.solution.covariance(2, 2), 4e-4 + 0.01, 1e-15);
  EXPECT_NEAR(r.solution.covariance(6, 6), 1e-6 + std::pow(1.0 * kDeg, 2), 1e-15);
  EXPECT_NEAR(r.integrity.vertical_protection_level_m, 5.33 * std::sqrt(0.0104), 1e-12);
  // 10 deg of yaw: D^2 = (10 deg)^2 / (4e-4 + 1e-6 + (1 deg)^2) = 43.17 -> still the INS.
  r = fde.evaluate(insState(), ndtResult(Eigen::Vector3d::Zero(), 10.0));
  EXPECT_EQ(r.choice, FdeChoice::kInsGnss);
  EXPECT_NEAR(r.test_statistic, std::pow(10.0 * kDeg, 2) / (4.01e-4 + std::pow(kDeg, 2)), 1e-9);
}

TEST(OdometryFde, ACovarianceRelativeToThePriorIsTestedAsItIsAndAddedToTheInsForTheChoice) {
  OdometryFdeParams p;
  p.ndt_covariance = "relative_to_prior";
  // The NDT deviates 0.1 m East from the INS with a 0.02 m std: the test is the same as for an
  // absolute covariance, D^2 = 0.01 / (0.04 + 4e-4).
  auto r = OdometryFde(p).evaluate(insState(), ndtResult(Eigen::Vector3d(0.1, 0.0, 0.0)));
  ASSERT_TRUE(r.test_performed);
  EXPECT_NEAR(r.test_statistic, 0.01 / 0.0404, 1e-12);
  EXPECT_TRUE(r.ndt_accepted);
  // The NDT pose carries the INS error on top of its deviation: 0.0404 m^2 > 0.04 m^2 East.
  EXPECT_EQ(r.choice, FdeChoice::kInsGnss);
  EXPECT_EQ(r.reason, "ins_more_accurate");
  // Output anyway, its published covariance and levels are the sum.
  p.choose = "ndt_when_consistent";
  r = OdometryFde(p).evaluate(insState(), ndtResult(Eigen::Vector3d(0.1, 0.0, 0.0)));
  EXPECT_EQ(r.choice, FdeChoice::kInsGnssLidar);
  EXPECT_NEAR(r.solution.covariance(0, 0), 0.04 + 4e-4, 1e-15);
  EXPECT_NEAR(r.solution.covariance(2, 2), 0.09 + 4e-4, 1e-15);
  EXPECT_NEAR(r.solution.covariance(8, 8), 4e-4 + 1e-6, 1e-15);  // yaw
  EXPECT_NEAR(r.integrity.vertical_protection_level_m, 5.33 * std::sqrt(0.0904), 1e-12);
}

TEST(OdometryFde, UnhealthyNdtIsExcludedWithoutTesting) {
  const OdometryFde fde;
  struct Case {
    const char* name;
    void (*spoil)(ScanMatch&);
    const char* health;
  };
  const Case cases[] = {
      {"diverged",
       [](ScanMatch& m) {
         m.converged = false;
         m.reason = "diverged";
       },
       "not_converged:diverged"},
      {"first scan", [](ScanMatch& m) { m.matched = m.converged = false; }, "not_matched"},
      {"low nvtl", [](ScanMatch& m) { m.nvtl = 0.5; }, "low_nvtl"},
      {"nan nvtl", [](ScanMatch& m) { m.nvtl = kNaN; }, "low_nvtl"},
      {"nan pose", [](ScanMatch& m) { m.body_in_map.translation().x() = kNaN; }, "pose_not_finite"},
      {"indefinite covariance", [](ScanMatch& m) { m.covariance(0, 1) = m.covariance(1, 0) = 1.0; },
       "covariance_not_positive_definite"},
  };
  for (const auto& c : cases) {
    ScanMatch ndt = ndtResult(Eigen::Vector3d(0.01, 0, 0));  // would pass the test
    c.spoil(ndt);
    const auto r = fde.evaluate(insState(), ndt);
    EXPECT_EQ(r.choice, FdeChoice::kInsGnss) << c.name;
    EXPECT_EQ(r.reason, "ndt_unhealthy") << c.name;
    EXPECT_EQ(r.ndt_health, c.health) << c.name;
    EXPECT_FALSE(r.test_performed) << c.name;
    EXPECT_TRUE(r.solution.position_enu_m.isApprox(insState().position_enu_m)) << c.name;
  }
}

TEST(OdometryFde, EpochsFartherApartThanTheOffsetAreNotCompared) {
  ScanMatch ndt = ndtResult(Eigen::Vector3d::Zero());
  ndt.t = 1.2;
  const auto r = OdometryFde().evaluate(insState(), ndt);
  EXPECT_EQ(r.choice, FdeChoice::kInsGnss);
  EXPECT_EQ(r.reason, "time_offset");
}

TEST(OdometryFde, BadInsInputFallsBackOrReportsNoSolution) {
  const OdometryFde fde;
  NavState ins = insState();
  ins.covariance = Eigen::Matrix<double, 9, 9>::Identity() * -1.0;  // unknown
  auto r = fde.evaluate(ins, ndtResult(Eigen::Vector3d(5, 0, 0)));
  EXPECT_EQ(r.choice, FdeChoice::kInsGnssLidar);
  EXPECT_EQ(r.reason, "ins_unusable_ndt_untested");
  EXPECT_EQ(r.ins_health, "covariance_unknown");
  EXPECT_FALSE(r.test_performed);

  ScanMatch diverged = ndtResult(Eigen::Vector3d::Zero());
  diverged.converged = false;
  diverged.reason = "diverged";
  r = fde.evaluate(ins, diverged);  // INS pose without covariance: the INS, no integrity
  EXPECT_EQ(r.choice, FdeChoice::kInsGnss);
  EXPECT_FALSE(r.integrity.available);
  EXPECT_EQ(r.integrity.reason, "position_covariance_unknown");
  EXPECT_TRUE(r.integrity.alert());

  ins = insState();
  ins.position_enu_m.z() = kNaN;
  r = fde.evaluate(ins, diverged);
  EXPECT_EQ(r.choice, FdeChoice::kNone);
  EXPECT_EQ(r.reason, "no_usable_solution");
  EXPECT_EQ(r.ins_health, "pose_not_finite");
  EXPECT_FALSE(r.integrity.available);
  EXPECT_EQ(r.integrity.reason, "no_solution");

  ins = insState();
  ins.attitude.coeffs() *= 2.0;  // not a unit quaternion
  r = fde.evaluate(ins, ndtResult(Eigen::Vector3d::Zero()));
  EXPECT_EQ(r.ins_health, "pose_rotation_not_orthonormal");
  EXPECT_EQ(r.choice, FdeChoice::kInsGnssLidar);
}

// Integrity

TEST(Integrity, HorizontalLevelUsesTheErrorEllipsesMajorAxis) {
  Eigen::Matrix3d p;
  p << 0.05, 0.03, 0.0, 0.03, 0.02, 0.0, 0.0, 0.0, 0.04;
  // Larger eigenvalue of [[0.05 0.03] [0.03 0.02]]: 0.035 + sqrt(0.015^2 + 0.03^2) = 0.068541.
  const double sigma_major = std::sqrt(0.035 + std::sqrt(0.015 * 0.015 + 0.03 * 0.03));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(p.topLeftCorner<2, 2>());
  EXPECT_NEAR(sigma_major, std::sqrt(eigen.eigenvalues()(1)), 1e-12);
  OdometryFdeParams params;
  params.horizontal_alert_limit_m = 1.5;
  params.vertical_alert_limit_m = 1.1;
  const auto s = integrityOf(2.0, "ins_gnss", p, params);
  ASSERT_TRUE(s.available);
  EXPECT_NEAR(s.horizontal_protection_level_m, 6.0 * sigma_major, 1e-12);  // 1.5708 m
  EXPECT_NEAR(s.vertical_protection_level_m, 5.33 * 0.2, 1e-12);           // 1.066 m
  EXPECT_TRUE(s.horizontal_alert);
  EXPECT_FALSE(s.vertical_alert);
  params.horizontal_k = 5.0;  // 1.309 m
  EXPECT_FALSE(integrityOf(2.0, "ins_gnss", p, params).horizontal_alert);

  p(0, 1) = p(1, 0) = 0.5;  // not positive definite
  const auto bad = integrityOf(2.0, "ins_gnss", p, params);
  EXPECT_FALSE(bad.available);
  EXPECT_EQ(bad.reason, "position_covariance_not_positive_definite");
  EXPECT_TRUE(bad.alert());
}
}  // namespace
}  // namespace ins_ndt_fdie::fdie
