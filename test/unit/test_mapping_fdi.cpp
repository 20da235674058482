/** @brief Unit tests of the FDIE checks and the mapping FDI (the three branches of Fig. 6). */
#include "fdie_test_support.h"

#include <gtest/gtest.h>

namespace ins_ndt_fdie::fdie {
namespace {

using namespace fdie_test;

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

// MappingFdi: the three branches of Fig. 6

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
}  // namespace
}  // namespace ins_ndt_fdie::fdie
