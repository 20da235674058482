/** @brief PoseTimeline: interpolation, bounded extrapolation, and the averaged-velocity prior. */
#include <gtest/gtest.h>
#include <ins_ndt_fdie/pose_timeline.h>

#include <cmath>

using namespace ins_ndt_fdie;

namespace {

/** Driving +x at `speed` m/s and turning at `yaw_rate` rad/s from the origin. */
Eigen::Isometry3d poseAt(double t, double speed = 10.0, double yaw_rate = 0.2) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(speed * t, 0.0, 0.0);
  p.linear() = Eigen::AngleAxisd(yaw_rate * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

double yawOf(const Eigen::Isometry3d& p) { return std::atan2(p.linear()(1, 0), p.linear()(0, 0)); }

PoseTimeline drive(int scans, double dt = 0.1) {
  PoseTimeline timeline(30.0, 1.0);
  for (int k = 0; k < scans; ++k) timeline.add(k * dt, poseAt(k * dt));
  return timeline;
}

}  // namespace

TEST(PoseTimelineTest, InterpolatesInsideAndExtrapolatesOnlyUpToTheLimit) {
  const PoseTimeline timeline = drive(10);  // 0 .. 0.9 s
  const auto mid = timeline.at(0.45);
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->translation().x(), 4.5, 1e-12);
  EXPECT_NEAR(yawOf(*mid), 0.09, 1e-12);
  const auto ahead = timeline.at(1.4);  // 0.5 s after the newest, within 1 s
  ASSERT_TRUE(ahead);
  EXPECT_NEAR(ahead->translation().x(), 14.0, 1e-9);
  EXPECT_NEAR(yawOf(*ahead), 0.28, 1e-9);
  EXPECT_FALSE(timeline.at(2.0));  // 1.1 s after the newest
  EXPECT_FALSE(timeline.extrapolated(2.0, 0.5));
  EXPECT_FALSE(PoseTimeline().at(0.0));
}

TEST(PoseTimelineTest, AveragedVelocityExtrapolatesAConstantMotionExactly) {
  const PoseTimeline timeline = drive(10);
  for (double baseline : {0.0, 0.3, 0.5, 5.0}) {  // 5 s: from the oldest pose
    const auto p = timeline.extrapolated(1.0, baseline);
    ASSERT_TRUE(p) << baseline;
    EXPECT_NEAR(p->translation().x(), 10.0, 1e-9) << baseline;
    EXPECT_NEAR(yawOf(*p), 0.2, 1e-9) << baseline;
  }
  const auto inside = timeline.extrapolated(0.45, 0.5);  // inside the span: interpolation
  ASSERT_TRUE(inside);
  EXPECT_TRUE(inside->isApprox(*timeline.at(0.45), 0.0));
}

TEST(PoseTimelineTest, AnErrorOfTheNewestPoseIsExtrapolatedWithTheBaselinesGain) {
  // The newest pose 1 cm off: the last two poses extrapolate it one interval ahead with gain 2
  // (the odometry prior's instability), a 0.5 s baseline with gain 1 + 0.1 / 0.5 = 1.2.
  PoseTimeline timeline(30.0, 1.0);
  for (int k = 0; k < 9; ++k) timeline.add(k * 0.1, poseAt(k * 0.1));
  Eigen::Isometry3d newest = poseAt(0.9);
  newest.translation().y() += 0.01;
  timeline.add(0.9, newest);
  EXPECT_NEAR(timeline.at(1.0)->translation().y(), 0.02, 1e-12);
  EXPECT_NEAR(timeline.extrapolated(1.0, 0.0)->translation().y(), 0.02, 1e-12);
  EXPECT_NEAR(timeline.extrapolated(1.0, 0.5)->translation().y(), 0.012, 1e-12);
  // Too few poses for a longer baseline: the last two, as at().
  const PoseTimeline two = drive(2);
  EXPECT_TRUE(two.extrapolated(0.2, 0.5)->isApprox(*two.at(0.2), 0.0));
}
