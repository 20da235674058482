/** @brief Known answers of the KITTI odometry drift on synthetic trajectories with set drifts. */
#include <ins_ndt_fdie/odometry_drift.h>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace ins_ndt_fdie {
namespace {

Eigen::Isometry3d pose(const Eigen::Vector3d& position, double yaw_rad) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = position;
  return p;
}

/** 1001 frames 1 m apart along x: 1000 m of straight road. */
std::vector<Eigen::Isometry3d> straightRoad() {
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i <= 1000; ++i) poses.push_back(pose(Eigen::Vector3d(i, 0.0, 0.0), 0.0));
  return poses;
}

TEST(OdometryDriftTest, ScaleAndClimbDriftGiveTheirPercentages) {
  const auto reference = straightRoad();
  std::vector<Eigen::Isometry3d> estimate;
  // 1 % too long and climbing 0.5 m per 100 m: error (0.01 L, 0, 0.005 L) on every segment.
  for (const auto& r : reference) {
    const double x = r.translation().x();
    estimate.push_back(pose(Eigen::Vector3d(1.01 * x, 0.0, 0.005 * x), 0.0));
  }
  const OdometryDrift drift = kittiOdometryDrift(reference, estimate);
  EXPECT_NEAR(drift.overall.translation_percent, 100.0 * std::hypot(0.01, 0.005), 1e-9);
  EXPECT_NEAR(drift.overall.height_percent, 0.5, 1e-9);
  EXPECT_NEAR(drift.overall.rotation_deg_per_100m, 0.0, 1e-9);
  ASSERT_EQ(drift.by_length.size(), 8u);
  // Starts every 10 frames up to 1000 - L: (1000 - L) / 10 + 1 segments of length L.
  for (const DriftStatistics& d : drift.by_length)
    EXPECT_EQ(d.segments, static_cast<size_t>((1000 - d.length_m) / 10 + 1)) << d.length_m;
  size_t total = 0;
  for (const DriftStatistics& d : drift.by_length) total += d.segments;
  EXPECT_EQ(drift.overall.segments, total);
}

TEST(OdometryDriftTest, TheEstimateFrameDoesNotMatter) {
  const auto reference = straightRoad();
  // Odometry starts in its own frame: the same drift seen from a turned, shifted world.
  const Eigen::Isometry3d world = pose(Eigen::Vector3d(-40.0, 7.0, 3.0), 1.1);
  std::vector<Eigen::Isometry3d> estimate;
  for (const auto& r : reference) {
    const double x = r.translation().x();
    estimate.push_back(world * pose(Eigen::Vector3d(1.01 * x, 0.0, 0.005 * x), 0.0));
  }
  const OdometryDrift drift = kittiOdometryDrift(reference, estimate);
  EXPECT_NEAR(drift.overall.translation_percent, 100.0 * std::hypot(0.01, 0.005), 1e-9);
  EXPECT_NEAR(drift.overall.height_percent, 0.5, 1e-9);
}

TEST(OdometryDriftTest, HeadingDriftIsRotationPerLength) {
  const auto reference = straightRoad();
  std::vector<Eigen::Isometry3d> estimate;
  const double yaw_per_m = 1e-4;  // 0.01 rad per 100 m
  for (const auto& r : reference)
    estimate.push_back(pose(r.translation(), yaw_per_m * r.translation().x()));
  const OdometryDrift drift = kittiOdometryDrift(reference, estimate);
  EXPECT_NEAR(drift.overall.rotation_deg_per_100m, 100.0 * yaw_per_m * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(drift.overall.height_percent, 0.0, 1e-9);
}

TEST(OdometryDriftTest, PerfectShortAndMismatchedInputs) {
  const auto reference = straightRoad();
  const OdometryDrift perfect = kittiOdometryDrift(reference, reference);
  EXPECT_NEAR(perfect.overall.translation_percent, 0.0, 1e-12);
  EXPECT_GT(perfect.overall.segments, 0u);
  const std::vector<Eigen::Isometry3d> short_road(reference.begin(), reference.begin() + 50);
  const OdometryDrift none = kittiOdometryDrift(short_road, short_road);
  EXPECT_EQ(none.overall.segments, 0u);
  EXPECT_TRUE(none.by_length.empty());
  EXPECT_THROW(kittiOdometryDrift(reference, short_road), std::invalid_argument);
}

}  // namespace
}  // namespace ins_ndt_fdie
