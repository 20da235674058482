/** @brief The LiDAR relative motions' adaptive noise scale learns how overconfident the
 * matcher's covariance is (lidar_motion_noise_scale_adaptive). */
#include <gtest/gtest.h>

#include "frame_boundary.h"
#include "gnss_generator.h"
#include "imu_generator.h"
#include "ins_gnss_core.h"
#include "kinematic_trajectory.h"
#include "relative_pose_model.h"

#include <cmath>
#include <random>
#include <vector>

namespace ins_ndt_fdie {
namespace {

const Geodetic kDatum{37.7210, -122.4723, 31.6};

struct MotionRun {
  std::vector<double> noise_scales;  ///< of every fused or tested relative motion, in order
  long fused = 0, rejected = 0, without_clone = 0;
};

/**
 * 40 s at 10 m/s (tactical IMU, 10 Hz GNSS of 0.5 m reported as such) with the relative
 * motion between scans every 0.1 s reported with 5 mm / 0.02 deg but drawn with
 * `error_factor` times those sigmas.
 */
MotionRun driveWithOverconfidentMotions(double error_factor, bool adaptive) {
  const sim::StraightLineTrajectory line(0.0, 40.0, {0.0, 0.0, 0.0}, 0.3, 0.0, 0.0, 10.0, 0.0);
  sim::ImuGeneratorParams imu_params;
  imu_params.seed = 11;
  sim::ImuGenerator imu(kDatum, imu_params);
  sim::GnssGeneratorParams gnss_params;
  gnss_params.seed = 12;
  sim::GnssGenerator gnss(kDatum, gnss_params);
  const std::vector<ImuSample> samples = imu.generate(line, 0.0, 40.0);
  const std::vector<sim::GnssEpoch> fixes = gnss.generate(line, 0.0, 40.0);

  ins::InsGnssParams params;
  params.imu_grade = "tactical";
  params.fault_isolation_enabled = true;
  params.lidar_motion_noise_scale_adaptive = adaptive;
  ins::InsGnssCore core(params);
  core.setDatum(kDatum);
  core.initializeFromReference(line.at(0.0).navState());
  std::mt19937 random(13);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double sigma_m = 0.005, sigma_rad = 0.02 * M_PI / 180.0;
  const auto pose = [&](double t) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() = line.at(t).q_enu_from_flu.toRotationMatrix();
    p.translation() = line.at(t).position_enu_m;
    return p;
  };
  const auto draw = [&](double sigma) -> Eigen::Vector3d {
    return error_factor * sigma * Eigen::Vector3d(normal(random), normal(random), normal(random));
  };
  Eigen::Matrix<double, 6, 6> reported = Eigen::Matrix<double, 6, 6>::Zero();
  reported.diagonal() << Eigen::Vector3d::Constant(sigma_m * sigma_m),
      Eigen::Vector3d::Constant(sigma_rad * sigma_rad);
  MotionRun run;
  size_t g = 0;
  int last_scan = -1;
  double last_scan_t = -1.0;  // the pose of each scan is cloned at its first IMU sample
  for (const ImuSample& sample : samples) {
    const double t = sample.t;
    while (g < fixes.size() && fixes[g].fix.t <= t) core.processGnssFix(fixes[g++].fix);
    const int scan = static_cast<int>(std::floor(t * 10.0 + 1e-9));
    const bool new_scan = scan != last_scan && t > 1.0;
    if (new_scan) core.requestPoseClone(t);
    core.processImu(sample);
    if (new_scan && last_scan_t > 0.0) {
      Eigen::Isometry3d measured = pose(t);
      measured.translation() += draw(sigma_m);
      const Eigen::Vector3d rotation_error = draw(sigma_rad);
      measured.linear() =
          Eigen::AngleAxisd(rotation_error.norm(), rotation_error.normalized()).toRotationMatrix() *
          measured.linear();
      const auto decision = core.fuseLidarMotion(
          last_scan_t, t, ins::relativePoseFromMap(pose(last_scan_t), measured, reported));
      if (decision) {
        run.noise_scales.push_back(decision->noise_scale);
        ++(decision->accepted ? run.fused : run.rejected);
      }
    }
    if (new_scan) last_scan_t = t;
    last_scan = scan;
  }
  run.without_clone = core.counters().lidar_motions_without_clone;
  return run;
}

double meanOfLast(const std::vector<double>& values, size_t count) {
  double sum = 0.0;
  for (size_t i = values.size() - count; i < values.size(); ++i) sum += values[i];
  return sum / static_cast<double>(count);
}

}  // namespace

class LidarMotionNoiseScaleTest : public ::testing::TestWithParam<double> {};

TEST_P(LidarMotionNoiseScaleTest, LearnsTheVarianceFactorOfTheMotionErrors) {
  const double factor = GetParam();
  const MotionRun run = driveWithOverconfidentMotions(factor, true);
  ASSERT_GT(run.noise_scales.size(), 300u) << run.without_clone << " without a clone";
  const double learnt = meanOfLast(run.noise_scales, 200);
  std::printf(
      "[ measured ] motion errors %.0f x the reported sigma: variance scale %.2f "
      "(known answer %.1f), %ld fused, %ld rejected\n",
      factor, learnt, factor * factor, run.fused, run.rejected);
  // The motions' errors dominate their prior (the INS over 0.1 s): the scale is ~factor².
  EXPECT_GT(learnt, 0.6 * factor * factor);
  EXPECT_LT(learnt, 1.5 * std::max(1.0, factor * factor));
  // With the learnt scale the chi² test passes the motions at about its probability.
  EXPECT_LT(static_cast<double>(run.rejected),
            0.05 * static_cast<double>(run.fused + run.rejected));
}

INSTANTIATE_TEST_SUITE_P(ErrorFactors, LidarMotionNoiseScaleTest,
                         ::testing::Values(1.0, 3.0, 10.0));

TEST(LidarMotionNoiseScaleTest, WithoutAdaptationOverconfidentMotionsAreRejected) {
  const MotionRun fixed = driveWithOverconfidentMotions(3.0, false);
  ASSERT_FALSE(fixed.noise_scales.empty());
  EXPECT_DOUBLE_EQ(fixed.noise_scales.back(), 1.0);
  // Errors 3 x the reported sigma: a 6-dof NIS ~9 x chi²(6), most beyond the 99 % gate.
  EXPECT_GT(fixed.rejected, fixed.fused);
}

}  // namespace ins_ndt_fdie
