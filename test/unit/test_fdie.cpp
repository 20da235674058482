/** @brief Unit tests of the FDIE arbitrator core: mapping FDI (Fig. 6), odometry FDE, integrity. */
// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's SelfAdjointEigenSolver.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <fdie_checks.h>
#include <mapping_fdi.h>
#include <odometry_fde.h>

#include <ins_ndt_fdie/config.h>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

namespace ins_ndt_fdie::fdie {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Matrix3d rotationRpy(double roll_deg, double pitch_deg, double yaw_deg) {
  return (Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d pose(double x, double y, double z, double roll_deg = 0.0, double pitch_deg = 0.0,
                       double yaw_deg = 0.0) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.linear() = rotationRpy(roll_deg, pitch_deg, yaw_deg);
  return p;
}

/** Prior covariance: position std 0.05 m, attitude std 0.1 deg on every axis. */
Matrix6d goodPriorCovariance() {
  Vector6d sd;
  sd << 0.05, 0.05, 0.05, 0.1 * kDeg, 0.1 * kDeg, 0.1 * kDeg;
  return sd.cwiseAbs2().asDiagonal();
}

MappingFdiParams testFdiParams() {
  MappingFdiParams p;
  p.max_height_change_m = 0.3;
  p.max_roll_change_deg = 1.0;
  p.average_window_scans = 4;
  p.height_compensation_m = 0.05;
  p.roll_compensation_deg = 0.1;
  p.max_prior_height_std_m = 0.5;
  p.max_prior_roll_std_deg = 1.0;
  p.history_timeout_s = 2.0;
  return p;
}

MappingFdiInput fdiInput(double t, const Eigen::Isometry3d& ndt, const Eigen::Isometry3d& prior) {
  MappingFdiInput in;
  in.t = t;
  in.ndt_body_in_map = ndt;
  in.prior_body_in_map = prior;
  in.prior_covariance = goodPriorCovariance();
  return in;
}

/** Accepted heights 9.0 (dropped by the window of 4), 10.0, 10.1, 10.2, 10.3 at t = 0..0.4 s,
 *  rolls 5 (dropped), 0, 0.2, 0.4, 0.6 deg; average 10.15 m and 0.3 deg, last 10.3 m, 0.6 deg. */
MappingFdi fdiWithHistory() {
  MappingFdi fdi(testFdiParams());
  const double heights[] = {9.0, 10.0, 10.1, 10.2, 10.3};
  const double rolls[] = {5.0, 0.0, 0.2, 0.4, 0.6};
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(fdi.commit(0.1 * i, pose(i, 0.0, heights[i], rolls[i])));
  EXPECT_EQ(fdi.historySize(), 4u);
  return fdi;
}

// ------------------------------------------------------------------------------------------
// Helpers
// ------------------------------------------------------------------------------------------

TEST(FdieChecks, RollReplacementKeepsYawAndPitch) {
  const Eigen::Matrix3d r = rotationRpy(2.0, -3.0, 120.0);
  EXPECT_NEAR(rollOf(r), 2.0 * kDeg, 1e-12);
  const Eigen::Matrix3d replaced = withRoll(r, -1.5 * kDeg);
  EXPECT_TRUE(replaced.isApprox(rotationRpy(-1.5, -3.0, 120.0), 1e-12));
}

TEST(FdieChecks, RollJacobianIsTheForwardAxisWhenLevelAndMatchesNumericDerivative) {
  // Level, heading north (yaw 90 deg): the roll axis is the map's y axis.
  EXPECT_TRUE(
      rollJacobianMapError(rotationRpy(0, 0, 90)).isApprox(Eigen::RowVector3d(0, 1, 0), 1e-12));
  const Eigen::Matrix3d r = rotationRpy(4.0, 7.0, -35.0);
  const Eigen::RowVector3d analytic = rollJacobianMapError(r);
  for (int axis = 0; axis < 3; ++axis) {
    const double h = 1e-6;
    const Eigen::Vector3d w = Eigen::Vector3d::Unit(axis) * h;
    const auto turned = [&](double sign) {
      return rollOf(Eigen::AngleAxisd(sign * h, w / h).toRotationMatrix() * r);
    };
    EXPECT_NEAR(analytic(axis), (turned(1) - turned(-1)) / (2 * h), 1e-7) << "axis " << axis;
  }
}

TEST(FdieChecks, CovarianceProblemsAreNamed) {
  EXPECT_EQ(covarianceProblem(Eigen::Matrix3d::Identity()), "");
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(0, 1) = m(1, 0) = 2.0;  // positive diagonal, eigenvalue -1
  EXPECT_EQ(covarianceProblem(m), "not_positive_definite");
  m = Eigen::Matrix3d::Identity();
  m(0, 1) = 0.5;
  EXPECT_EQ(covarianceProblem(m), "not_symmetric");
  m = Eigen::Matrix3d::Identity();
  m(2, 2) = kNaN;
  EXPECT_EQ(covarianceProblem(m), "not_finite");
  EXPECT_EQ(covarianceProblem(-Eigen::Matrix3d::Identity()), "unknown");
  EXPECT_EQ(covarianceProblem(Eigen::Matrix3d::Zero()), "not_positive_definite");
  Eigen::Isometry3d skewed = Eigen::Isometry3d::Identity();
  skewed.linear()(0, 0) = 1.1;
  EXPECT_EQ(poseProblem(skewed), "rotation_not_orthonormal");
  EXPECT_EQ(poseProblem(pose(1, 2, 3, 4, 5, 6)), "");
}

// ------------------------------------------------------------------------------------------
// MappingFdi: the three branches of Fig. 6
// ------------------------------------------------------------------------------------------

TEST(MappingFdi, WithinThresholdKeepsTheNdtPoseUnchanged) {
  MappingFdi fdi = fdiWithHistory();
  const Eigen::Isometry3d ndt = pose(5.0, 0.3, 10.55, 1.4, 0.5, 10.0);  // +0.25 m, +0.8 deg
  const auto r = fdi.evaluate(fdiInput(0.5, ndt, pose(5.0, 0.3, 10.4, 0.5, 0.5, 10.0)));
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.height.branch, FdiBranch::kKept);
  EXPECT_EQ(r.height.reason, "within_threshold");
  EXPECT_NEAR(r.height.ndt_change, 0.25, 1e-12);
  EXPECT_EQ(r.roll.branch, FdiBranch::kKept);
  EXPECT_NEAR(r.roll.ndt_change, 0.8 * kDeg, 1e-12);
  EXPECT_FALSE(r.corrected());
  EXPECT_TRUE(r.corrected_body_in_map.isApprox(ndt, 1e-12));
  EXPECT_EQ(r.history_size, 4);
}

TEST(MappingFdi, HeightJumpWithGoodPriorTakesThePriorsHeight) {
  MappingFdi fdi = fdiWithHistory();
  const Eigen::Isometry3d ndt = pose(5.0, 0.3, 10.8, 0.6, 1.0, 10.0);  // +0.5 m
  const auto r = fdi.update(fdiInput(0.5, ndt, pose(5.1, 0.2, 10.35, 0.3, 1.0, 10.0)));
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.height.branch, FdiBranch::kReplacedByPrior);
  EXPECT_EQ(r.height.reason, "ndt_beyond_prior_within");
  EXPECT_NEAR(r.height.ndt_change, 0.5, 1e-12);
  EXPECT_NEAR(r.height.prior_change, 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(r.height.output_value, 10.35);
  EXPECT_EQ(r.roll.branch, FdiBranch::kKept);
  EXPECT_TRUE(r.corrected());
  // x, y and the whole rotation stay NDT's; only the height changed.
  EXPECT_TRUE(r.corrected_body_in_map.translation().isApprox(Eigen::Vector3d(5.0, 0.3, 10.35)));
  EXPECT_TRUE(r.corrected_body_in_map.linear().isApprox(ndt.linear(), 1e-12));
  // update() committed the corrected pose: it is the next scan's reference.
  const auto next = fdi.evaluate(fdiInput(0.6, pose(6, 0, 10.4), pose(6, 0, 10.4)));
  EXPECT_DOUBLE_EQ(next.height.reference, 10.35);
  EXPECT_EQ(fdi.historySize(), 4u);
}

TEST(MappingFdi, HeightJumpWithBadPriorTakesTheAveragePlusCompensation) {
  MappingFdi fdi = fdiWithHistory();
  // NDT +0.7 m and prior +0.5 m from the last accepted 10.3 m: average 10.15 + 0.05 toward NDT.
  auto r = fdi.evaluate(fdiInput(0.5, pose(5, 0, 11.0, 0.6), pose(5, 0, 10.8, 0.6)));
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.height.branch, FdiBranch::kAveraged);
  EXPECT_EQ(r.height.reason, "ndt_and_prior_beyond");
  EXPECT_NEAR(r.height.average, 10.15, 1e-12);  // the window of 4 dropped the 9.0
  EXPECT_NEAR(r.height.output_value, 10.20, 1e-12);
  EXPECT_NEAR(r.corrected_body_in_map.translation().z(), 10.20, 1e-12);
  // A fault downward: the compensation is subtracted.
  r = fdi.evaluate(fdiInput(0.5, pose(5, 0, 9.6, 0.6), pose(5, 0, 9.7, 0.6)));
  EXPECT_EQ(r.height.branch, FdiBranch::kAveraged);
  EXPECT_NEAR(r.height.output_value, 10.10, 1e-12);
  // Zero compensation: the average itself.
  MappingFdiParams p = testFdiParams();
  p.height_compensation_m = 0.0;
  MappingFdi plain(p);
  for (int i = 0; i < 3; ++i) plain.commit(i * 0.1, pose(i, 0, 1.0 + 0.1 * i));
  r = plain.evaluate(fdiInput(0.3, pose(3, 0, 3.0), pose(3, 0, 2.0)));
  EXPECT_EQ(r.height.branch, FdiBranch::kAveraged);
  EXPECT_NEAR(r.height.output_value, 1.1, 1e-12);
}

TEST(MappingFdi, BranchBoundariesSitAtTheThresholds) {
  const MappingFdi fdi = fdiWithHistory();  // last accepted 10.3 m, 0.6 deg
  const auto height_branch = [&](double ndt_z, double prior_z) {
    return fdi.evaluate(fdiInput(0.5, pose(5, 0, ndt_z, 0.6), pose(5, 0, prior_z, 0.6)))
        .height.branch;
  };
  EXPECT_EQ(height_branch(10.59, 10.3), FdiBranch::kKept);
  EXPECT_EQ(height_branch(10.01, 10.3), FdiBranch::kKept);
  EXPECT_EQ(height_branch(10.61, 10.59), FdiBranch::kReplacedByPrior);
  EXPECT_EQ(height_branch(9.99, 10.01), FdiBranch::kReplacedByPrior);
  EXPECT_EQ(height_branch(10.61, 10.61), FdiBranch::kAveraged);
  EXPECT_EQ(height_branch(9.99, 9.99), FdiBranch::kAveraged);
  const auto roll_branch = [&](double ndt_roll_deg, double prior_roll_deg) {
    return fdi
        .evaluate(fdiInput(0.5, pose(5, 0, 10.3, ndt_roll_deg), pose(5, 0, 10.3, prior_roll_deg)))
        .roll.branch;
  };
  EXPECT_EQ(roll_branch(1.59, 0.6), FdiBranch::kKept);
  EXPECT_EQ(roll_branch(-0.41, 0.6), FdiBranch::kReplacedByPrior);
  EXPECT_EQ(roll_branch(1.61, 1.59), FdiBranch::kReplacedByPrior);
  EXPECT_EQ(roll_branch(1.61, 1.61), FdiBranch::kAveraged);
  EXPECT_EQ(roll_branch(-0.41, -0.41), FdiBranch::kAveraged);
}

TEST(MappingFdi, UncertainPriorIsNotAReferenceAndTheAverageIsTaken) {
  MappingFdi fdi = fdiWithHistory();
  MappingFdiInput in = fdiInput(0.5, pose(5, 0, 10.8, 0.6), pose(5, 0, 10.35, 0.6));
  in.prior_covariance(2, 2) = 0.6 * 0.6;  // height std 0.6 m > 0.5 m
  const auto r = fdi.evaluate(in);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.height.branch, FdiBranch::kAveraged);
  EXPECT_EQ(r.height.reason, "ndt_beyond_prior_unusable");
  EXPECT_NE(r.height.detail.find("prior height std 0.6 m"), std::string::npos) << r.height.detail;
  EXPECT_NEAR(r.height.output_value, 10.20, 1e-12);
  EXPECT_TRUE(std::isnan(r.height.prior_change));
}

TEST(MappingFdi, RollJumpTakesThePriorsRollThenTheAverage) {
  MappingFdi fdi = fdiWithHistory();
  // Roll +2.4 deg from the last accepted 0.6 deg; prior +0.4 deg: the prior's roll.
  const Eigen::Isometry3d ndt = pose(5, 0, 10.35, 3.0, 2.0, 45.0);
  auto r = fdi.evaluate(fdiInput(0.5, ndt, pose(5, 0, 10.35, 1.0, 2.0, 45.0)));
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.height.branch, FdiBranch::kKept);
  EXPECT_EQ(r.roll.branch, FdiBranch::kReplacedByPrior);
  EXPECT_NEAR(r.roll.output_value, 1.0 * kDeg, 1e-12);
  EXPECT_TRUE(r.corrected_body_in_map.linear().isApprox(rotationRpy(1.0, 2.0, 45.0), 1e-12));
  // Prior +1.9 deg too: average of 0, 0.2, 0.4, 0.6 deg = 0.3 deg, + 0.1 deg toward NDT.
  r = fdi.evaluate(fdiInput(0.5, ndt, pose(5, 0, 10.35, 2.5, 2.0, 45.0)));
  EXPECT_EQ(r.roll.branch, FdiBranch::kAveraged);
  EXPECT_NEAR(r.roll.average, 0.3 * kDeg, 1e-12);
  EXPECT_NEAR(r.roll.output_value, 0.4 * kDeg, 1e-12);
  EXPECT_TRUE(r.corrected_body_in_map.linear().isApprox(rotationRpy(0.4, 2.0, 45.0), 1e-12));
}

TEST(MappingFdi, PriorRollStdComesFromTheAttitudeCovarianceAboutTheForwardAxis) {
  MappingFdi fdi = fdiWithHistory();
  // Heading north: roll is the rotation about map y. A 2 deg std there makes the prior unusable
  // for roll (> 1 deg); the same std about map x (pitch) would not.
  MappingFdiInput in = fdiInput(0.5, pose(5, 0, 10.3, 3.0, 0, 90), pose(5, 0, 10.3, 0.6, 0, 90));
  in.prior_covariance(4, 4) = std::pow(2.0 * kDeg, 2);
  auto r = fdi.evaluate(in);
  EXPECT_EQ(r.roll.reason, "ndt_beyond_prior_unusable");
  EXPECT_NE(r.roll.detail.find("prior roll std 2 deg"), std::string::npos) << r.roll.detail;
  EXPECT_EQ(r.height.branch, FdiBranch::kKept);
  in.prior_covariance = goodPriorCovariance();
  in.prior_covariance(3, 3) = std::pow(2.0 * kDeg, 2);
  r = fdi.evaluate(in);
  EXPECT_EQ(r.roll.branch, FdiBranch::kReplacedByPrior);
}

TEST(MappingFdi, WithoutHistoryTheReferenceIsThePrior) {
  MappingFdi fdi(testFdiParams());
  auto r = fdi.evaluate(fdiInput(0.0, pose(0, 0, 10.5), pose(0, 0, 10.0)));
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.history_size, 0);
  EXPECT_EQ(r.height.branch, FdiBranch::kReplacedByPrior);
  EXPECT_EQ(r.height.reason, "no_history_ndt_beyond");
  EXPECT_DOUBLE_EQ(r.height.output_value, 10.0);
  r = fdi.evaluate(fdiInput(0.0, pose(0, 0, 10.2), pose(0, 0, 10.0)));
  EXPECT_EQ(r.height.branch, FdiBranch::kKept);
  EXPECT_EQ(r.height.reason, "within_threshold");
  // No history and no usable prior: nothing to check against, kept and said so.
  r = fdi.evaluate(fdiInput(0.0, pose(0, 0, 10.5), pose(kNaN, 0, 10.0)));
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.height.reason, "no_history_prior_unusable");
  EXPECT_NE(r.height.detail.find("prior pose not_finite"), std::string::npos) << r.height.detail;
  EXPECT_DOUBLE_EQ(r.corrected_body_in_map.translation().z(), 10.5);
}

TEST(MappingFdi, AGapLongerThanTheTimeoutStartsANewHistory) {
  MappingFdi fdi = fdiWithHistory();  // last accepted at t = 0.4 s
  const auto r = fdi.update(fdiInput(3.0, pose(5, 0, 20.5), pose(5, 0, 20.0)));
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.history_size, 0);
  EXPECT_EQ(r.height.reason, "no_history_ndt_beyond");
  EXPECT_EQ(fdi.historySize(), 1u);
}

TEST(MappingFdi, BadInputIsRejectedWithAReasonAndLeavesTheHistory) {
  MappingFdi fdi = fdiWithHistory();
  const Eigen::Isometry3d prior = pose(5, 0, 10.35);
  auto r = fdi.update(fdiInput(0.5, pose(kNaN, 0, 10.3), prior));
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.reason, "ndt_pose_not_finite");
  EXPECT_EQ(r.height.branch, FdiBranch::kRejected);
  EXPECT_FALSE(r.corrected());
  ASSERT_TRUE(r.has_corrected_pose);  // the usable prior is offered as the fallback
  EXPECT_TRUE(r.corrected_body_in_map.isApprox(prior));
  EXPECT_EQ(fdi.historySize(), 4u);

  Eigen::Isometry3d skewed = pose(5, 0, 10.3);
  skewed.linear() *= 1.01;
  r = fdi.update(fdiInput(0.5, skewed, pose(kNaN, 0, 0)));
  EXPECT_EQ(r.reason, "ndt_pose_rotation_not_orthonormal");
  EXPECT_FALSE(r.has_corrected_pose);

  r = fdi.update(fdiInput(0.4, pose(5, 0, 10.3), prior));  // same stamp as the last accepted
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.reason.rfind("stamp_not_increasing", 0), 0u) << r.reason;
  EXPECT_FALSE(fdi.commit(0.3, prior));
  EXPECT_FALSE(fdi.commit(0.5, pose(kNaN, 0, 0)));
  EXPECT_EQ(fdi.historySize(), 4u);

  // A prior covariance that is not positive definite: the prior is not trusted, reason given.
  MappingFdiInput in = fdiInput(0.5, pose(5, 0, 10.8), prior);
  in.prior_covariance(0, 1) = in.prior_covariance(1, 0) = 1.0;
  r = fdi.evaluate(in);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.height.reason, "ndt_beyond_prior_unusable");
  EXPECT_NE(r.height.detail.find("prior covariance not_positive_definite"), std::string::npos)
      << r.height.detail;
  // ... unless the std checks are off: then the covariance is not used at all.
  MappingFdiParams p = testFdiParams();
  p.max_prior_height_std_m = p.max_prior_roll_std_deg = 0.0;
  MappingFdi unchecked(p);
  unchecked.commit(0.4, pose(0, 0, 10.3));
  EXPECT_EQ(unchecked.evaluate(in).height.branch, FdiBranch::kReplacedByPrior);
}

TEST(MappingFdi, PersistentHeightFaultFollowsThePriorFromTheFirstFaultyScan) {
  // A 10 Hz drive up a 5 % grade at 10 m/s (+0.05 m per scan); from scan 10 on, NDT sits 0.6 m
  // high (a wrong optimum carried by the map). The window sits 1 cm off the prior's frame: every
  // faulty scan takes the last accepted height plus the prior's change, i.e. the truth's height
  // in the window's frame (+0.01 m), not the prior's (+0.02 m).
  MappingFdi fdi(testFdiParams());
  for (int k = 0; k < 20; ++k) {
    const double truth = 0.05 * k;
    const double ndt_z = truth + (k >= 10 ? 0.6 : 0.0) + 0.01;
    const auto r = fdi.update(fdiInput(0.1 * k, pose(k, 0, ndt_z), pose(k, 0, truth + 0.02)));
    ASSERT_TRUE(r.valid) << r.reason;
    if (k < 10) {
      EXPECT_EQ(r.height.branch, FdiBranch::kKept) << "scan " << k;
      EXPECT_NEAR(r.corrected_body_in_map.translation().z(), ndt_z, 1e-12);
    } else {
      EXPECT_EQ(r.height.branch, FdiBranch::kReplacedByPrior) << "scan " << k;
      EXPECT_NEAR(r.corrected_body_in_map.translation().z(), truth + 0.01, 1e-12);
    }
  }
}

/** History in the window's frame (heights 10.0..10.3 m, rolls 0..0.6 deg) with priors 2 m
 *  higher and 0.5 deg more rolled: the window's frame sits off the prior's. */
MappingFdi fdiWithOffsetHistory() {
  MappingFdi fdi(testFdiParams());
  for (int i = 0; i < 4; ++i) {
    const double z = 10.0 + 0.1 * i, roll = 0.2 * i;
    EXPECT_TRUE(fdi.commit(0.1 * i, pose(i, 0, z, roll), pose(i, 0, z + 2.0, roll + 0.5)));
  }
  return fdi;
}

TEST(MappingFdi, TheWindowFramesOffsetFromThePriorCancels) {
  MappingFdi fdi = fdiWithOffsetHistory();  // last accepted 10.3 m / 0.6 deg, its prior 12.3 / 1.1
  // The NDT and the prior both moved up 0.1 m: kept, although they are 2 m apart.
  auto r = fdi.evaluate(fdiInput(0.4, pose(4, 0, 10.4, 0.6), pose(4, 0, 12.4, 1.1)));
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.height.branch, FdiBranch::kKept);
  EXPECT_NEAR(r.height.prior_change, 0.1, 1e-12);
  EXPECT_EQ(r.roll.branch, FdiBranch::kKept);
  EXPECT_NEAR(r.roll.prior_change, 0.0, 1e-12);
  // NDT jumps 0.5 m, the prior moves 0.05 m: the last accepted height plus the prior's change,
  // in the window's frame (10.35 m), not the prior's height (12.35 m).
  r = fdi.update(fdiInput(0.4, pose(4, 0, 10.8, 2.6), pose(4, 0, 12.35, 1.4)));
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.height.branch, FdiBranch::kReplacedByPrior);
  EXPECT_NEAR(r.height.prior_change, 0.05, 1e-12);
  EXPECT_NEAR(r.corrected_body_in_map.translation().z(), 10.35, 1e-12);
  EXPECT_EQ(r.roll.branch, FdiBranch::kReplacedByPrior);  // +2 deg; prior +0.3 deg
  EXPECT_NEAR(r.roll.output_value, 0.9 * kDeg, 1e-12);
  EXPECT_TRUE(r.corrected_body_in_map.linear().isApprox(rotationRpy(0.9, 0, 0), 1e-12));
  // update() recorded the prior of that scan: the next prior change is measured from 12.35 m.
  r = fdi.evaluate(fdiInput(0.5, pose(5, 0, 10.40, 0.9), pose(5, 0, 12.40, 1.4)));
  EXPECT_NEAR(r.height.reference, 10.35, 1e-12);
  EXPECT_NEAR(r.height.prior_change, 0.05, 1e-12);
  EXPECT_EQ(r.height.branch, FdiBranch::kKept);
}

TEST(MappingFdi, BothChangesBeyondTakeTheWindowsAverageNotThePriors) {
  MappingFdi fdi = fdiWithOffsetHistory();  // window average 10.15 m, prior average 12.15 m
  const auto r = fdi.evaluate(fdiInput(0.4, pose(4, 0, 11.0, 0.6), pose(4, 0, 12.9, 1.1)));
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.height.branch, FdiBranch::kAveraged);
  EXPECT_NEAR(r.height.prior_change, 0.6, 1e-12);
  EXPECT_NEAR(r.height.output_value, 10.20, 1e-12);  // 10.15 + 0.05 toward the NDT
}

TEST(MappingFdi, ParamsRejectUnknownKeysAndOutOfRangeValues) {
  using mrpt::containers::yaml;
  const auto p = loadParams<MappingFdiParams>(yaml::FromText("max_height_change_m: 0.2\n"), "t");
  EXPECT_DOUBLE_EQ(p.max_height_change_m, 0.2);
  EXPECT_THROW(loadParams<MappingFdiParams>(yaml::FromText("max_height_m: 0.2\n"), "t"),
               ConfigError);
  EXPECT_THROW(loadParams<MappingFdiParams>(yaml::FromText("average_window_scans: 0\n"), "t"),
               ConfigError);
  EXPECT_THROW(loadParams<OdometryFdeParams>(yaml::FromText("false_alarm_probability: 0.9\n"), "t"),
               ConfigError);
}

// ------------------------------------------------------------------------------------------
// OdometryFde
// ------------------------------------------------------------------------------------------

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
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(0.2 * kDeg, Eigen::Vector3d::UnitZ()) * insState().attitude.toRotationMatrix();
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

// ------------------------------------------------------------------------------------------
// Integrity
// ------------------------------------------------------------------------------------------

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
