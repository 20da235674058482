/** @brief Stochastic cloning: bookkeeping, the relative pose model and delayed fusion. */
#include <gtest/gtest.h>

#include "error_state_ekf.h"
#include "frame_boundary.h"
#include "gnss_generator.h"
#include "imu_generator.h"
#include "ins_gnss_core.h"
#include "kinematic_trajectory.h"
#include "measurement_models.h"
#include "pose_clones.h"
#include "relative_pose_model.h"

#include <cmath>
#include <memory>
#include <optional>
#include <random>

namespace ins_ndt_fdie {
namespace {

using ins::CovarianceMatrix;
using ins::InsState;
using ins::kCloneDim;
using ins::kStateCount;
using ins::PoseClones;
using ins::StateIndex;

const Geodetic kDatum{37.7210, -122.4723, 31.6};

CovarianceMatrix randomCovariance(int seed) {
  std::srand(seed);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(kStateCount, kStateCount);
  return CovarianceMatrix(a * a.transpose() / kStateCount) + CovarianceMatrix::Identity() * 0.01;
}

Eigen::Matrix<double, kCloneDim, kStateCount> poseRows() {
  Eigen::Matrix<double, kCloneDim, kStateCount> j =
      Eigen::Matrix<double, kCloneDim, kStateCount>::Zero();
  j.block<3, 3>(0, StateIndex::kPosition).setIdentity();
  j.block<3, 3>(3, StateIndex::kAttitude).setIdentity();
  return j;
}

InsState stateAt(double latitude_deg, double heading_rad) {
  InsState s;
  s.latitude_rad = latitude_deg * M_PI / 180.0;
  s.longitude_rad = -2.1;
  s.height_m = 30.0;
  s.q_ned_from_frd = Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(-0.03, Eigen::Vector3d::UnitX());
  return s;
}

}  // namespace

TEST(PoseClonesTest, AugmentedCovarianceBlocksHaveTheirKnownValues) {
  const CovarianceMatrix p = randomCovariance(1);
  const Eigen::Matrix<double, kCloneDim, kStateCount> j = poseRows();
  PoseClones clones;
  InsState s;
  s.t = 1.0;
  clones.add(s, p);
  ASSERT_EQ(clones.size(), 1u);
  EXPECT_TRUE(clones.cross().isApprox(j * p, 1e-12));
  EXPECT_TRUE(clones.own().isApprox(j * p * j.transpose(), 1e-12));

  // Propagate x by Phi, then clone again: the clones' mutual covariance is J P Phi^T J^T.
  const CovarianceMatrix phi = CovarianceMatrix::Identity() + 0.1 * randomCovariance(2);
  clones.propagate(phi);
  const CovarianceMatrix p2 = phi * p * phi.transpose();
  s.t = 2.0;
  clones.add(s, p2);
  ASSERT_EQ(clones.size(), 2u);
  const Eigen::MatrixXd between = clones.own().topRightCorner(6, 6);
  EXPECT_TRUE(between.isApprox(j * p * phi.transpose() * j.transpose(), 1e-12));
  const Eigen::MatrixXd between_transposed = clones.own().bottomLeftCorner(6, 6);
  EXPECT_TRUE(between_transposed.isApprox(between.transpose()));
  const Eigen::MatrixXd newest = clones.cross().bottomRows(6);
  EXPECT_TRUE(newest.isApprox(j * p2, 1e-12));
  EXPECT_EQ(clones.indexOf(2.0, 1e-9), 1);
  EXPECT_EQ(clones.indexOf(1.5, 1e-9), -1);

  clones.remove(0);  // the second clone's blocks remain
  ASSERT_EQ(clones.size(), 1u);
  EXPECT_DOUBLE_EQ(clones.clones()[0].t, 2.0);
  EXPECT_TRUE(clones.own().isApprox(j * p2 * j.transpose(), 1e-12));
  EXPECT_TRUE(clones.cross().isApprox(j * p2, 1e-12));
}

TEST(PoseClonesTest, RelativePoseJacobianMatchesNumeric) {
  PoseClones clones;
  const CovarianceMatrix zero = CovarianceMatrix::Zero();
  InsState a = stateAt(37.72, 0.4), b = stateAt(37.72001, 0.45);
  a.t = 1.0, b.t = 1.1;
  b.longitude_rad += 2e-7;
  clones.add(a, zero);
  clones.add(b, zero);
  ins::RelativePose measured;
  measured.translation_frd_m = Eigen::Vector3d(1.2, 0.1, -0.05);
  measured.rotation_frd =
      Eigen::AngleAxisd(0.04, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()).toRotationMatrix();
  const ins::CloneMeasurement m = ins::relativePoseMeasurement(clones, 0, 1, measured);
  ASSERT_EQ(m.jacobian.rows(), 6);
  ASSERT_EQ(m.jacobian.cols(), 12);
  for (int column = 0; column < 12; ++column) {
    // Positions are stored as latitude/longitude: a step below 1e-4 m drowns in their rounding.
    const double step = (column % 6) < 3 ? 1e-4 : 1e-6;
    PoseClones perturbed;
    InsState pa = a, pb = b;
    ins::ErrorVector error = ins::ErrorVector::Zero();
    const int block = (column % 6) < 3 ? StateIndex::kPosition : StateIndex::kAttitude;
    error(block + column % 3) = step;
    ins::injectErrorState(error, column < 6 ? pa : pb);
    perturbed.add(pa, zero);
    perturbed.add(pb, zero);
    const ins::CloneMeasurement mp = ins::relativePoseMeasurement(perturbed, 0, 1, measured);
    // nu = z - h(x (+) dx): d nu / d dx = -H.
    const Eigen::VectorXd numeric = -(mp.innovation - m.innovation) / step;
    EXPECT_TRUE(numeric.isApprox(m.jacobian.col(column), 1e-4) ||
                (numeric - m.jacobian.col(column)).norm() < 1e-5)
        << "column " << column << "\nnumeric  " << numeric.transpose() << "\nanalytic "
        << m.jacobian.col(column).transpose();
  }
}

TEST(PoseClonesTest, RelativePoseFromMapRotatesIntoTheEarlierBody) {
  Eigen::Isometry3d from = Eigen::Isometry3d::Identity(), to = Eigen::Isometry3d::Identity();
  from.linear() =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // north
  from.translation() = Eigen::Vector3d(10.0, 5.0, 1.0);
  to.linear() = from.linear();
  to.translation() = Eigen::Vector3d(10.0, 7.0, 1.5);  // 2 m north, 0.5 m up
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  covariance.diagonal() << 4.0, 1.0, 9.0, 0.01, 0.04, 0.09;  // east, north, up, rotations
  const ins::RelativePose r = ins::relativePoseFromMap(from, to, covariance);
  // Forward 2 m, up 0.5 m: FRD (2, 0, -0.5); no rotation.
  EXPECT_TRUE(r.translation_frd_m.isApprox(Eigen::Vector3d(2.0, 0.0, -0.5), 1e-12));
  EXPECT_TRUE(r.rotation_frd.isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  // Forward = north (1), right = east (4), down = up (9).
  EXPECT_TRUE(r.covariance.diagonal().isApprox(
      (Eigen::Matrix<double, 6, 1>() << 1.0, 4.0, 9.0, 0.04, 0.01, 0.09).finished(), 1e-12));
}

namespace {

/** A noise-free 10 m/s drive started with a wrong velocity and heading. */
struct AidedLine {
  sim::StraightLineTrajectory line{0.0, 20.0, {0.0, 0.0, 0.0}, 0.2, 0.0, 0.0, 10.0, 0.0};
  sim::ImuGenerator generator{kDatum, sim::ImuGeneratorParams::noiseFree(100.0)};

  std::unique_ptr<ins::InsGnssCore> start() const {
    ins::InsGnssParams params;
    params.imu_grade = "tactical";
    auto core = std::make_unique<ins::InsGnssCore>(params);
    core->setDatum(kDatum);
    NavState nav = line.at(0.0).navState();
    nav.velocity_enu_mps += Eigen::Vector3d(0.003, -0.004, 0.0);
    nav.attitude = Eigen::AngleAxisd(0.0001, Eigen::Vector3d::UnitZ()) * nav.attitude;
    core->initializeFromReference(nav);
    return core;
  }

  /** The truth's relative motion from t_from to t_to (sigma 1 mm, 0.06 deg). */
  ins::RelativePose motion(double t_from, double t_to) const {
    Eigen::Isometry3d from = Eigen::Isometry3d::Identity(), to = Eigen::Isometry3d::Identity();
    from.linear() = line.at(t_from).q_enu_from_flu.toRotationMatrix();
    from.translation() = line.at(t_from).position_enu_m;
    to.linear() = line.at(t_to).q_enu_from_flu.toRotationMatrix();
    to.translation() = line.at(t_to).position_enu_m;
    Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
    covariance.diagonal() << 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6;
    return ins::relativePoseFromMap(from, to, covariance);
  }

  /**
   * Runs to 3 s with clones at 1.0 and 1.1 s and an absolute pose at 1.2 s; the relative
   * motion 1.0 -> 1.1 is fused when the IMU has reached `fuse_at_s` (none: never).
   */
  std::unique_ptr<ins::InsGnssCore> run(std::optional<double> fuse_at_s) const {
    std::unique_ptr<ins::InsGnssCore> core_owner = start();
    ins::InsGnssCore& core = *core_owner;
    const Eigen::Matrix<double, 6, 6> pose_covariance =
        (Eigen::Matrix<double, 6, 1>() << 0.25, 0.25, 0.25, 1e-4, 1e-4, 1e-4)
            .finished()
            .asDiagonal();
    for (int k = 1; k <= 300; ++k) {
      const double t = k * 0.01;
      if (k == 100 || k == 110) core.requestPoseClone(t);
      if (k == 120) {
        const sim::TrajectorySample truth = line.at(t);
        core.fusePose(t, truth.position_enu_m, truth.q_enu_from_flu, pose_covariance);
      }
      core.processImu(generator.idealSample(line.at(t)));
      if (fuse_at_s && std::abs(t - *fuse_at_s) < 1e-9) {
        EXPECT_TRUE(core.fuseLidarMotion(1.0, 1.1, motion(1.0, 1.1)).has_value());
      }
    }
    return core_owner;
  }
};

}  // namespace

TEST(PoseClonesTest, DelayedRelativeMotionEqualsFusionOnTime) {
  const AidedLine drive;
  const auto on_time = drive.run(1.1);   // when the IMU reaches the later clone
  const auto delayed = drive.run(1.25);  // 150 ms later, after a pose update
  const auto without = drive.run(std::nullopt);
  const NavState a = *on_time->navState(), b = *delayed->navState(), c = *without->navState();
  const NavState truth = drive.line.at(3.0).navState();
  // The relative motion matters (velocity error), and when it is fused does not.
  const double error_on_time = (a.velocity_enu_mps - truth.velocity_enu_mps).norm();
  const double error_without = (c.velocity_enu_mps - truth.velocity_enu_mps).norm();
  EXPECT_LT(error_on_time, 0.5 * error_without);
  // Equal up to the EKF's linearization about a nominal state corrected at another time.
  const double correction_mps = (a.velocity_enu_mps - c.velocity_enu_mps).norm();
  EXPECT_LT((a.velocity_enu_mps - b.velocity_enu_mps).norm(), 1e-3 * correction_mps);
  EXPECT_LT((a.position_enu_m - b.position_enu_m).norm(), 1e-3 * correction_mps * 3.0);
  EXPECT_LT(a.attitude.angularDistance(b.attitude), 1e-6);
  EXPECT_NEAR(a.covariance.trace(), b.covariance.trace(), 1e-4 * a.covariance.trace());
  EXPECT_EQ(delayed->counters().lidar_motions_fused, 1);
}

TEST(PoseClonesTest, MissingCloneOrBadCovarianceIsCountedNotFused) {
  const AidedLine drive;
  std::unique_ptr<ins::InsGnssCore> core_owner = drive.start();
  ins::InsGnssCore& core = *core_owner;
  for (int k = 1; k <= 150; ++k) {
    if (k == 100 || k == 110) core.requestPoseClone(k * 0.01);
    core.processImu(drive.generator.idealSample(drive.line.at(k * 0.01)));
  }
  core.requestPoseClone(0.5);  // already passed
  EXPECT_EQ(core.counters().pose_clones_late_skipped, 1);
  EXPECT_FALSE(core.fuseLidarMotion(0.9, 1.1, drive.motion(0.9, 1.1)).has_value());
  EXPECT_EQ(core.counters().lidar_motions_without_clone, 1);
  ins::RelativePose bad = drive.motion(1.0, 1.1);
  bad.covariance = -Eigen::Matrix<double, 6, 6>::Identity();
  const auto decision = core.fuseLidarMotion(1.0, 1.1, bad);
  ASSERT_TRUE(decision.has_value());
  EXPECT_FALSE(decision->accepted);
  EXPECT_EQ(decision->reason, ins::DecisionReason::kRejectedNumerical);
  ins::RelativePose far = drive.motion(1.1, 1.6);
  far.translation_frd_m.x() += 5.0;  // 5 m off: isolated by the gate
  core.requestPoseClone(1.6);
  core.processImu(drive.generator.idealSample(drive.line.at(1.6)));
  const auto rejected = core.fuseLidarMotion(1.1, 1.6, far);
  ASSERT_TRUE(rejected.has_value());
  EXPECT_EQ(rejected->reason, ins::DecisionReason::kRejectedChi2) << "lambda " << rejected->lambda;
  EXPECT_EQ(core.counters().lidar_motions_rejected, 2);
}

}  // namespace ins_ndt_fdie

namespace ins_ndt_fdie {
namespace {

/**
 * 30 s at 10 m/s with a tactical IMU and 10 Hz GNSS (0.5 m, reported as such), a 5 s NLOS
 * jump of `jump_m` east from t = 12 s; with `aided`, the relative motion between scans every
 * 0.1 s (the truth's, 5 mm / 0.02 deg noise). Returns the largest 2D error from the jump to
 * 10 s after it.
 */
double largestErrorAroundAJump(bool aided, double jump_m) {
  const sim::StraightLineTrajectory line(0.0, 40.0, {0.0, 0.0, 0.0}, 0.3, 0.0, 0.0, 10.0, 0.0);
  sim::ImuGeneratorParams imu_params;
  imu_params.seed = 5;
  sim::ImuGenerator imu(kDatum, imu_params);
  sim::GnssGeneratorParams gnss_params;
  gnss_params.seed = 6;
  sim::NlosEvent jump;
  jump.window = {12.0, 5.0};
  jump.offset_enu_m = Eigen::Vector3d(jump_m, 0.0, 0.0);
  gnss_params.scheduled_nlos = {jump};
  sim::GnssGenerator gnss(kDatum, gnss_params);
  const std::vector<ImuSample> samples = imu.generate(line, 0.0, 30.0);
  const std::vector<sim::GnssEpoch> fixes = gnss.generate(line, 0.0, 30.0);

  ins::InsGnssParams params;
  params.imu_grade = "tactical";
  params.gate.lockout_readmission = "by_cause";  // as the tactical pipelines
  ins::InsGnssCore core(params);
  core.setDatum(kDatum);
  core.initializeFromReference(line.at(0.0).navState());
  std::mt19937 random(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double sigma_m = 0.005, sigma_rad = 0.02 * M_PI / 180.0;
  const auto pose = [&](double t) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() = line.at(t).q_enu_from_flu.toRotationMatrix();
    p.translation() = line.at(t).position_enu_m;
    return p;
  };
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  covariance.diagonal() << Eigen::Vector3d::Constant(sigma_m * sigma_m),
      Eigen::Vector3d::Constant(sigma_rad * sigma_rad);
  const ins::MapFrame map(kDatum);
  size_t g = 0;
  int last_scan = -1;
  double largest_m = 0.0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const double t = samples[i].t;
    while (g < fixes.size() && fixes[g].fix.t <= t) core.processGnssFix(fixes[g++].fix);
    const int scan = static_cast<int>(std::floor(t * 10.0 + 1e-9));
    if (aided && scan != last_scan && t > 1.0) core.requestPoseClone(0.1 * (scan + 1));
    core.processImu(samples[i]);
    if (aided && scan != last_scan && last_scan >= 10) {
      const double from = 0.1 * last_scan, to = 0.1 * scan;
      Eigen::Isometry3d measured = pose(to);
      measured.translation() +=
          sigma_m * Eigen::Vector3d(normal(random), normal(random), normal(random));
      core.fuseLidarMotion(from, to, ins::relativePoseFromMap(pose(from), measured, covariance));
    }
    last_scan = scan;
    if (t >= 12.0 && t <= 27.0 && core.navState()) {
      const Eigen::Vector3d e = core.navState()->position_enu_m - line.at(t).position_enu_m;
      largest_m = std::max(largest_m, e.head<2>().norm());
    }
  }
  return largest_m;
}

}  // namespace

class AidedFilterNlosTest : public ::testing::TestWithParam<double> {};

TEST_P(AidedFilterNlosTest, LidarMotionsLetTheGateRejectAGnssJump) {
  const double unaided = largestErrorAroundAJump(false, GetParam());
  const double aided = largestErrorAroundAJump(true, GetParam());
  RecordProperty("unaided_max_2d_m", std::to_string(unaided));
  RecordProperty("aided_max_2d_m", std::to_string(aided));
  std::printf("[ measured ] %.0f m jump for 5 s: largest 2D error unaided %.2f m, aided %.2f m\n",
              GetParam(), unaided, aided);
  EXPECT_LT(aided, 0.5 * unaided);
  EXPECT_LT(aided, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Jumps, AidedFilterNlosTest, ::testing::Values(5.0, 10.0, 20.0, 40.0));

}  // namespace ins_ndt_fdie
