/** @brief Plugin types <-> ROS messages: every conversion round-trips; the Octomap md5sum. */
#include "conversions.h"
#include "octomap_conversions.h"

#include "wire_round_trip.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <ros/serialization.h>

#include <cmath>

using namespace ins_ndt_fdie;
namespace rc = ins_ndt_fdie::ros_conversions;

namespace {

using ins_ndt_fdie::test::overTheWire;

Eigen::Matrix<double, 9, 9> spdCovariance() {
  Eigen::Matrix<double, 9, 9> a;
  for (int r = 0; r < 9; ++r)
    for (int c = 0; c < 9; ++c) a(r, c) = 0.01 * std::sin(1.0 + r * 9 + c);
  return a * a.transpose() + Eigen::Matrix<double, 9, 9>::Identity() * 0.04;
}

NavState sampleState() {
  NavState s;
  s.t = 1234.56789;
  s.position_enu_m = {12.5, -3.25, 1.125};
  s.velocity_enu_mps = {4.0, 1.5, -0.25};
  s.attitude =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()));
  s.covariance = spdCovariance();
  return s;
}

}  // namespace

TEST(RosMessages, OctomapHasTheMd5sumOfOctomapMsgs) {
  EXPECT_STREQ(ros::message_traits::MD5Sum<ins_ndt_fdie_msgs::Octomap>::value(),
               "9a45536b45c5e409cd49f04bb2d9999f");
  EXPECT_STREQ(ros::message_traits::DataType<ins_ndt_fdie_msgs::Octomap>::value(),
               "ins_ndt_fdie/Octomap");
}

TEST(RosConversions, NavStateRoundTrips) {
  const NavState s = sampleState();
  const auto m = overTheWire(rc::toRos(s, "ins_gnss_fi", rc::Frames{}));
  EXPECT_EQ(m.source, "ins_gnss_fi");
  EXPECT_EQ(m.header.frame_id, "map");
  EXPECT_EQ(m.child_frame_id, "base_link");
  EXPECT_DOUBLE_EQ(m.pose_covariance[3 * 6 + 3], s.covariance(6, 6)) << "attitude block";
  const NavState back = rc::fromRos(m);
  EXPECT_NEAR(back.t, s.t, 1e-9);
  EXPECT_EQ(back.position_enu_m, s.position_enu_m);
  EXPECT_EQ(back.velocity_enu_mps, s.velocity_enu_mps);
  EXPECT_EQ(back.attitude.coeffs(), s.attitude.coeffs());
  EXPECT_EQ(back.covariance, s.covariance);
}

/** Parameter: has_velocity, has_attitude. */
class OdometryRoundTrip : public ::testing::TestWithParam<std::tuple<bool, bool>> {};

TEST_P(OdometryRoundTrip, SolutionRoundTripsThroughOdometry) {
  NavSolution s;
  s.solution = "ndt_fde";
  s.state = sampleState();
  std::tie(s.has_velocity, s.has_attitude) = GetParam();
  if (!s.has_velocity) s.state.covariance.block<3, 3>(3, 3) = -Eigen::Matrix3d::Identity();
  if (!s.has_attitude) s.state.covariance.block<3, 3>(6, 6) = -Eigen::Matrix3d::Identity();
  if (!s.has_velocity || !s.has_attitude) {  // no cross terms with an unknown block
    const auto keep = s.state.covariance;
    s.state.covariance.setZero();
    s.state.covariance.block<3, 3>(0, 0) = keep.block<3, 3>(0, 0);
    s.state.covariance.block<3, 3>(3, 3) = keep.block<3, 3>(3, 3);
    s.state.covariance.block<3, 3>(6, 6) = keep.block<3, 3>(6, 6);
  }
  if (!s.has_attitude) s.state.attitude = Eigen::Quaterniond::Identity();
  if (!s.has_velocity) s.state.velocity_enu_mps.setZero();
  const nav_msgs::Odometry m = overTheWire(rc::toOdometry(s, rc::Frames{}));
  EXPECT_EQ(m.header.frame_id, "map");
  EXPECT_EQ(m.child_frame_id, "base_link");
  const NavSolution back = rc::fromOdometry(m, "ndt_fde");
  EXPECT_EQ(back.has_velocity, s.has_velocity);
  EXPECT_EQ(back.has_attitude, s.has_attitude);
  EXPECT_NEAR(back.state.t, s.state.t, 1e-9);
  EXPECT_EQ(back.state.position_enu_m, s.state.position_enu_m);
  EXPECT_LT((back.state.velocity_enu_mps - s.state.velocity_enu_mps).norm(), 1e-12);
  EXPECT_LT(back.state.attitude.angularDistance(s.state.attitude), 1e-12);
  // The pose and velocity blocks (cross terms position/attitude - velocity are not in Odometry).
  for (int b : {0, 6})
    for (int c : {0, 6})
      EXPECT_LT(
          (back.state.covariance.block<3, 3>(b, c) - s.state.covariance.block<3, 3>(b, c)).norm(),
          1e-12)
          << b << "," << c;
  EXPECT_LT((back.state.covariance.block<3, 3>(3, 3) - s.state.covariance.block<3, 3>(3, 3)).norm(),
            1e-12);
}

INSTANTIATE_TEST_SUITE_P(RosConversions, OdometryRoundTrip,
                         ::testing::Combine(::testing::Bool(), ::testing::Bool()));

TEST(RosConversions, OdometryTwistIsInTheBodyFrame) {
  NavSolution s;
  s.state = sampleState();
  s.has_velocity = s.has_attitude = true;
  s.state.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  s.state.velocity_enu_mps = {0.0, 5.0, 0.0};  // heading north = the body's x axis
  const nav_msgs::Odometry m = rc::toOdometry(s, rc::Frames{});
  EXPECT_NEAR(m.twist.twist.linear.x, 5.0, 1e-12);
  EXPECT_NEAR(m.twist.twist.linear.y, 0.0, 1e-12);
}

TEST(RosConversions, ScanMatchRoundTrips) {
  ScanMatch s;
  s.t = 100.25;
  s.body_in_map.translate(Eigen::Vector3d(1, 2, 3))
      .rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  s.prior_body_in_map.translate(Eigen::Vector3d(1.1, 2, 3));
  for (int i = 0; i < 36; ++i) s.covariance(i / 6, i % 6) = 0.001 * (i + 1);
  for (int i = 0; i < 36; ++i) s.registration_covariance(i / 6, i % 6) = 0.002 * (i + 1);
  s.window_id = 3, s.fdi_height_branch = "prior", s.fdi_roll_branch = "kept";
  s.matched = s.converged = true;
  s.reason = "converged", s.detail = "3 iterations";
  s.used_idm = true, s.selection_reason = "few_clusters", s.cluster_count = 4;
  s.along_track_share = 0.6, s.score = 812.5, s.nvtl = 2.25, s.overlap_ratio = 0.9;
  s.transformation_probability = 0.8, s.min_hessian_eigenvalue = 12.0;
  s.matched_points = 900, s.iterations = 7, s.subset_iterations = 3, s.overlap_iterations = 1;
  s.degenerate_directions = 1, s.points_in = 28000, s.points_used = 1000;
  s.deskew_ms = 0.5, s.roi_ms = 0.25, s.voxel_ms = 1.5, s.selection_ms = 0.125;
  s.match_ms = 6.0, s.window_update_ms = 2.0, s.total_ms = 11.0, s.total_cpu_ms = 15.0;
  const auto m = overTheWire(rc::toRos(s, "ndt", rc::Frames{}));
  EXPECT_EQ(m.method, "idm_ndt");
  const ScanMatch b = rc::fromRos(m);
  EXPECT_NEAR(b.t, s.t, 1e-9);
  EXPECT_TRUE(b.body_in_map.isApprox(s.body_in_map, 1e-12));
  EXPECT_TRUE(b.prior_body_in_map.isApprox(s.prior_body_in_map, 1e-12));
  EXPECT_EQ(b.covariance, s.covariance);
  EXPECT_EQ(b.registration_covariance, s.registration_covariance);
  EXPECT_EQ(std::tie(b.window_id, b.fdi_height_branch, b.fdi_roll_branch),
            std::tie(s.window_id, s.fdi_height_branch, s.fdi_roll_branch));
  EXPECT_EQ(std::tie(b.matched, b.converged, b.reason, b.detail, b.used_idm, b.selection_reason),
            std::tie(s.matched, s.converged, s.reason, s.detail, s.used_idm, s.selection_reason));
  EXPECT_EQ(std::tie(b.cluster_count, b.matched_points, b.iterations, b.subset_iterations,
                     b.overlap_iterations, b.degenerate_directions, b.points_in, b.points_used),
            std::tie(s.cluster_count, s.matched_points, s.iterations, s.subset_iterations,
                     s.overlap_iterations, s.degenerate_directions, s.points_in, s.points_used));
  EXPECT_EQ(std::tie(b.along_track_share, b.score, b.nvtl, b.overlap_ratio,
                     b.transformation_probability, b.min_hessian_eigenvalue),
            std::tie(s.along_track_share, s.score, s.nvtl, s.overlap_ratio,
                     s.transformation_probability, s.min_hessian_eigenvalue));
  EXPECT_EQ(std::tie(b.deskew_ms, b.roi_ms, b.voxel_ms, b.selection_ms, b.match_ms,
                     b.window_update_ms, b.total_ms, b.total_cpu_ms),
            std::tie(s.deskew_ms, s.roi_ms, s.voxel_ms, s.selection_ms, s.match_ms,
                     s.window_update_ms, s.total_ms, s.total_cpu_ms));
}

TEST(RosConversions, FdieDecisionRoundTrips) {
  FdieDecision d;
  d.t = 55.5;
  d.solution = "ndt_fde", d.choice = "ins_gnss_lidar", d.reason = "ndt_consistent";
  d.detail = "D2 3.1 <= 22.5", d.ndt_health = "ok";
  d.test_performed = true, d.test_statistic = 3.1, d.test_threshold = 22.458, d.test_dof = 6;
  d.fdi_height_branch = "average", d.fdi_roll_branch = "kept", d.fed_back = true;
  const auto m = overTheWire(rc::toRos(d, rc::Frames{}));
  EXPECT_EQ(m.choice, ins_ndt_fdie_msgs::FdieDecision::CHOICE_INS_GNSS_LIDAR);
  EXPECT_EQ(m.header.frame_id, "map");
  const FdieDecision b = rc::fromRos(m);
  EXPECT_NEAR(b.t, d.t, 1e-9);
  EXPECT_EQ(std::tie(b.solution, b.choice, b.reason, b.detail, b.ndt_health),
            std::tie(d.solution, d.choice, d.reason, d.detail, d.ndt_health));
  EXPECT_EQ(std::tie(b.test_performed, b.test_statistic, b.test_threshold, b.test_dof),
            std::tie(d.test_performed, d.test_statistic, d.test_threshold, d.test_dof));
  EXPECT_EQ(std::tie(b.fdi_height_branch, b.fdi_roll_branch, b.fed_back),
            std::tie(d.fdi_height_branch, d.fdi_roll_branch, d.fed_back));
}

TEST(RosConversions, IntegrityStatusRoundTrips) {
  IntegrityStatus s;
  s.t = 12.25, s.solution = "ndt_fde", s.available = true, s.reason = "ok";
  s.horizontal_protection_level_m = 0.61, s.vertical_protection_level_m = 0.9;
  s.lateral_protection_level_m = 0.4, s.longitudinal_protection_level_m = 0.5;
  s.horizontal_alert_limit_m = 0.72, s.vertical_alert_limit_m = 1.47;
  s.lateral_alert_limit_m = 0.72, s.longitudinal_alert_limit_m = 1.4;
  s.horizontal_alert = false, s.vertical_alert = true;
  const IntegrityStatus b = rc::fromRos(overTheWire(rc::toRos(s, rc::Frames{})));
  EXPECT_NEAR(b.t, s.t, 1e-9);
  EXPECT_EQ(std::tie(b.solution, b.available, b.reason),
            std::tie(s.solution, s.available, s.reason));
  EXPECT_EQ(std::tie(b.horizontal_protection_level_m, b.vertical_protection_level_m,
                     b.lateral_protection_level_m, b.longitudinal_protection_level_m),
            std::tie(s.horizontal_protection_level_m, s.vertical_protection_level_m,
                     s.lateral_protection_level_m, s.longitudinal_protection_level_m));
  EXPECT_EQ(std::tie(b.horizontal_alert_limit_m, b.vertical_alert_limit_m, b.lateral_alert_limit_m,
                     b.longitudinal_alert_limit_m),
            std::tie(s.horizontal_alert_limit_m, s.vertical_alert_limit_m, s.lateral_alert_limit_m,
                     s.longitudinal_alert_limit_m));
  EXPECT_EQ(std::tie(b.horizontal_alert, b.vertical_alert),
            std::tie(s.horizontal_alert, s.vertical_alert));
}

TEST(RosConversions, HealthRoundTripsThroughDiagnosticStatus) {
  HealthReport h{HealthLevel::kWarn, "scans skipped", {{"scans", "12"}, {"skipped", "2"}}};
  const auto m = overTheWire(rc::toRos(h, "host: ndt", "host"));
  EXPECT_EQ(m.level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_EQ(m.name, "host: ndt");
  const HealthReport b = rc::fromRos(m);
  EXPECT_EQ(b.level, h.level);
  EXPECT_EQ(b.reason, h.reason);
  EXPECT_EQ(b.values, h.values);
}

TEST(RosConversions, FixThroughTheDatumAndTransform) {
  const Datum datum = Datum::fromOrigin({22.3, 114.17, 10.0});
  NavSolution s;
  s.state = sampleState();
  const auto fix = rc::toNavSatFix(s, datum, rc::Frames{});
  EXPECT_LT(
      (datum.toEnu({fix.latitude, fix.longitude, fix.altitude}) - s.state.position_enu_m).norm(),
      1e-6);
  EXPECT_EQ(fix.position_covariance_type, sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN);
  const auto t = rc::toTransform(s.state, rc::Frames{"map", "base"});
  EXPECT_EQ(t.child_frame_id, "base");
  EXPECT_EQ(t.transform.translation.x, s.state.position_enu_m.x());
  EXPECT_EQ(t.transform.rotation.w, s.state.attitude.w());
}

TEST(RosConversions, OctomapRoundTripsBinaryAndFull) {
  octomap::OcTree tree(0.2);
  for (double x = 0.0; x < 2.0; x += 0.2) tree.updateNode(octomap::point3d(x, 1.0, 0.5), true);
  tree.updateNode(octomap::point3d(-1.0, -1.0, 0.1), false);
  const auto binary = overTheWire(rc::toBinaryOctomap(tree));
  EXPECT_TRUE(binary.binary);
  EXPECT_EQ(binary.id, "OcTree");
  EXPECT_DOUBLE_EQ(binary.resolution, 0.2);
  auto from_binary = rc::fromOctomap(binary);
  auto* b = dynamic_cast<octomap::OcTree*>(from_binary.get());
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->size(), tree.size());
  ASSERT_NE(b->search(1.0, 1.0, 0.5), nullptr);
  EXPECT_TRUE(b->isNodeOccupied(b->search(1.0, 1.0, 0.5)));
  const auto full = overTheWire(rc::toFullOctomap(tree));
  EXPECT_FALSE(full.binary);
  auto from_full = rc::fromOctomap(full);
  auto* f = dynamic_cast<octomap::OcTree*>(from_full.get());
  ASSERT_NE(f, nullptr);
  EXPECT_FLOAT_EQ(f->search(1.0, 1.0, 0.5)->getLogOdds(), tree.search(1.0, 1.0, 0.5)->getLogOdds());
  EXPECT_FALSE(f->isNodeOccupied(f->search(-1.0, -1.0, 0.1)));
}

TEST(RosConversions, BadOctomapMessagesAreErrors) {
  ins_ndt_fdie_msgs::Octomap m;
  m.binary = true, m.id = "OcTree", m.resolution = 0.0;
  EXPECT_THROW(rc::fromOctomap(m), std::runtime_error) << "zero resolution";
  m.resolution = 0.1, m.id = "NoSuchTree", m.binary = false;
  EXPECT_THROW(rc::fromOctomap(m), std::runtime_error) << "unknown tree type";
  m.id = "OcTree", m.binary = true, m.data = {1, 2, 3};
  EXPECT_THROW(rc::fromOctomap(m), std::runtime_error) << "trailing bytes";
  octomap::OcTree tree(0.1);
  for (double x = 0.0; x < 3.0; x += 0.1) tree.updateNode(octomap::point3d(x, x, 0.0), true);
  auto truncated = rc::toBinaryOctomap(tree);
  truncated.data.resize(truncated.data.size() / 2);
  EXPECT_THROW(rc::fromOctomap(truncated), std::runtime_error) << "truncated";
}
