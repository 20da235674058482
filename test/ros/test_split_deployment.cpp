/**
 * @brief The split deployment's ROS layer: the events between its nodelets round-trip through
 * ins_ndt_fdie/PipelineEvent exactly (stamps to the last bit), and a nodelet's plugin list is
 * checked against the pipeline file (unknown names, wrong kinds: errors naming them).
 */
#include "hosted_plugins.h"
#include "part_message_conversions.h"
#include "wire_round_trip.h"

#include <ins_ndt_fdie/map_events.h>

#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/gnss_lockout_event.h>

#include <gtest/gtest.h>

namespace ins_ndt_fdie {
namespace {

namespace rc = ros_conversions;
using test::overTheWire;

/** A message through the wire and back (as another process would receive it). */
PartMessage roundTrip(const PartMessage& m) {
  return rc::fromRos(overTheWire(rc::toRos(m, rc::Frames{})));
}

PartMessage withEvent(std::shared_ptr<const TimedEvent> e) {
  PartMessage m;
  m.plugin = "ins_gnss_fi";
  m.cause = {12.345678901234567, "/imu/data"};
  m.path = {0, 1, 3, 0};
  m.datum = Geodetic{22.3, 114.17, 5.25};
  m.event = std::move(e);
  return m;
}

NavState someState(Time t) {
  NavState s;
  s.t = t;
  s.position_enu_m = {1.5, -2.25, 0.125};
  s.velocity_enu_mps = {3.0, 0.5, -0.01};
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  for (int i = 0; i < 9; ++i) s.covariance(i, i) = 0.01 * (i + 1);
  s.covariance(0, 1) = s.covariance(1, 0) = 0.002;
  return s;
}

TEST(SplitDeploymentMessages, CauseDatumAndPathRoundTrip) {
  const PartMessage m = withEvent(std::make_shared<NavStateEvent>("f", someState(12.34)));
  const PartMessage back = roundTrip(m);
  EXPECT_EQ(back.plugin, m.plugin);
  EXPECT_EQ(back.cause, m.cause);
  EXPECT_EQ(back.path, m.path);
  ASSERT_TRUE(back.datum);
  EXPECT_EQ(back.datum->latitude_deg, 22.3);
  EXPECT_EQ(back.datum->height_m, 5.25);
  EXPECT_FALSE(back.finishing);
}

TEST(SplitDeploymentMessages, MarkAtTheEndOfDataRoundTrips) {
  PartMessage mark;
  mark.plugin = "fdie";
  mark.cause = endOfDataCause(3);
  mark.finishing = true;
  mark.generation = 3;
  const PartMessage back = roundTrip(mark);
  EXPECT_EQ(back.event, nullptr);
  EXPECT_EQ(back.cause, endOfDataCause(3));
  EXPECT_TRUE(back.finishing);
  EXPECT_EQ(back.generation, 3u);
  EXPECT_TRUE(endOfInputsCause() < endOfDataCause(0));
  EXPECT_TRUE(endOfDataCause(9) < endOfDataCause(10));
}

TEST(SplitDeploymentMessages, NavStateAndSolutionKeepTheExactStamp) {
  const Time t = 1600000000.123456789;  // not a whole number of nanoseconds in binary
  const PartMessage state =
      roundTrip(withEvent(std::make_shared<NavStateEvent>("f", someState(t))));
  const auto* s = state.event->getAs<NavStateEvent>();
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->source, "f");
  EXPECT_EQ(s->stamp_s, t);
  EXPECT_EQ(s->state.t, t);
  EXPECT_EQ(s->state.position_enu_m, someState(t).position_enu_m);
  EXPECT_EQ(s->state.covariance, someState(t).covariance);
  EXPECT_EQ(s->state.attitude.coeffs(), someState(t).attitude.coeffs());

  NavSolution solution{"rts", someState(t), true, false};
  const PartMessage back = roundTrip(withEvent(std::make_shared<NavSolutionEvent>(solution)));
  const auto* n = back.event->getAs<NavSolutionEvent>();
  ASSERT_NE(n, nullptr);
  EXPECT_EQ(n->solution.solution, "rts");
  EXPECT_EQ(n->solution.state.t, t);
  EXPECT_TRUE(n->solution.has_velocity);
  EXPECT_FALSE(n->solution.has_attitude);
  EXPECT_EQ(n->solution.state.velocity_enu_mps, solution.state.velocity_enu_mps);
}

TEST(SplitDeploymentMessages, ScanMatchDecisionAndIntegrityKeepTheExactStamp) {
  const Time t = 1234.000000000123;
  ScanMatch match;
  match.t = t;
  match.window_id = 4;
  match.converged = true;
  match.body_in_map.translation() = Eigen::Vector3d(10.0, -3.0, 0.5);
  match.body_in_map.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  match.prior_body_in_map = match.body_in_map * Eigen::Translation3d(0.1, 0.2, 0.0);
  match.registration_covariance(2, 2) = 0.04;
  const PartMessage m = roundTrip(withEvent(std::make_shared<ScanMatchEvent>("fdie", match)));
  const auto* s = m.event->getAs<ScanMatchEvent>();
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->source, "fdie");
  EXPECT_EQ(s->match.t, t);
  EXPECT_EQ(s->match.window_id, 4);
  EXPECT_TRUE(s->match.converged);
  EXPECT_EQ(s->match.body_in_map.matrix(), match.body_in_map.matrix());  // bit for bit
  EXPECT_EQ(s->match.prior_body_in_map.matrix(), match.prior_body_in_map.matrix());
  EXPECT_EQ(s->match.registration_covariance, match.registration_covariance);

  FdieDecision d;
  d.t = t;
  d.solution = "ndt_fde";
  d.choice = "ins_gnss_lidar";
  const PartMessage decision = roundTrip(withEvent(std::make_shared<FdieDecisionEvent>(d)));
  ASSERT_NE(decision.event->getAs<FdieDecisionEvent>(), nullptr);
  EXPECT_EQ(decision.event->getAs<FdieDecisionEvent>()->decision.t, t);
  EXPECT_EQ(decision.event->getAs<FdieDecisionEvent>()->decision.choice, "ins_gnss_lidar");

  IntegrityStatus i;
  i.t = t;
  i.solution = "ins_gnss_lidar";
  i.horizontal_protection_level_m = 2.5;
  const PartMessage integrity = roundTrip(withEvent(std::make_shared<IntegrityEvent>(i)));
  ASSERT_NE(integrity.event->getAs<IntegrityEvent>(), nullptr);
  EXPECT_EQ(integrity.event->getAs<IntegrityEvent>()->status.t, t);
  EXPECT_EQ(integrity.event->getAs<IntegrityEvent>()->status.horizontal_protection_level_m, 2.5);
}

TEST(SplitDeploymentMessages, ARegisteredScanRoundTripsExactly) {
  Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
  body.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  body.translation() = Eigen::Vector3d(5.0, -2.0, 0.25);
  auto points = std::make_shared<const std::vector<Eigen::Vector3f>>(
      std::vector<Eigen::Vector3f>{{1.f, 2.f, 3.f}, {-4.5f, 0.125f, 7.f}});
  const PartMessage m = roundTrip(withEvent(
      std::make_shared<RegisteredScanEvent>(1234.5678901, "ins_gnss_lidar", "map", body, points)));
  const auto* r = m.event->getAs<RegisteredScanEvent>();
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->stamp_s, 1234.5678901);
  EXPECT_EQ(r->solution, "ins_gnss_lidar");
  EXPECT_EQ(r->frame_id, "map");
  EXPECT_EQ(r->body_in_map.matrix(), body.matrix());
  EXPECT_EQ(*r->points_in_map, *points);
  ins_ndt_fdie_msgs::PipelineEvent torn = rc::toRos(withEvent(m.event), rc::Frames{});
  torn.map_points.pop_back();  // not 3 values a point
  EXPECT_THROW(rc::fromRos(torn), std::invalid_argument);
}

TEST(SplitDeploymentMessages, AGnssLockOutKeepsItsSourceKindAndStamp) {
  const Time t = 1600000123.123456789;
  const PartMessage lockout = roundTrip(
      withEvent(std::make_shared<GnssLockoutEvent>("ins_gnss_fi", t, false, "gnss_vertical")));
  const auto* e = lockout.event->getAs<GnssLockoutEvent>();
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->stamp_s, t);
  EXPECT_EQ(e->source, "ins_gnss_fi");
  EXPECT_FALSE(e->started);
  EXPECT_EQ(e->kind, "gnss_vertical");
}

TEST(SplitDeploymentMessages, AnEventWithoutAKindOrAPayloadIsAnError) {
  EXPECT_THROW(rc::toRos(withEvent(std::make_shared<EndOfDataEvent>(1.0)), rc::Frames{}),
               std::invalid_argument);
  ins_ndt_fdie_msgs::PipelineEvent no_payload;
  no_payload.kind = ins_ndt_fdie_msgs::PipelineEvent::KIND_SCAN_MATCH;
  EXPECT_THROW(rc::fromRos(no_payload), std::invalid_argument);
  no_payload.kind = 99;
  EXPECT_THROW(rc::fromRos(no_payload), std::invalid_argument);
}

/** A pipeline file's plugins (what hostedPlugins() reads: names and classes). */
PipelineConfig aidedPipeline() {
  PipelineConfig c;
  c.path = "aided.yaml";
  for (const auto& [name, cls] : std::vector<std::pair<std::string, std::string>>{
           {"ins_gnss_lidar", "ins_ndt_fdie::InsGnssFilter"},
           {"ins_gnss_fi", "ins_ndt_fdie::InsGnssFilter"},
           {"ndt", "ins_ndt_fdie::NdtMatcher"},
           {"fdie", "ins_ndt_fdie::FdieArbitrator"},
           {"integrity", "ins_ndt_fdie::IntegrityMonitor"}}) {
    PluginSpec spec;
    spec.name = name;
    spec.class_name = cls;
    c.plugins.push_back(spec);
  }
  return c;
}

const ros_host::PluginKind kFilter{"INS/GNSS filter", {"ins_ndt_fdie::InsGnssFilter"}};
const ros_host::PluginKind kFdie{
    "FDIE arbitrator", {"ins_ndt_fdie::FdieArbitrator", "ins_ndt_fdie::IntegrityMonitor"}};

TEST(SplitDeploymentPlugins, WithoutAListEveryPluginOfTheKindInFileOrder) {
  using V = std::vector<std::string>;
  EXPECT_EQ(ros_host::hostedPlugins(aidedPipeline(), kFilter, {}),
            (V{"ins_gnss_lidar", "ins_gnss_fi"}));
  EXPECT_EQ(ros_host::hostedPlugins(aidedPipeline(), kFdie, {}), (V{"fdie", "integrity"}));
  EXPECT_EQ(ros_host::hostedPlugins(aidedPipeline(), kFdie, {"integrity"}), (V{"integrity"}));
  EXPECT_EQ(
      ros_host::hostedPlugins(aidedPipeline(), {"dynamic map", {"ins_ndt_fdie::DynamicMap"}}, {}),
      V{});
  EXPECT_EQ(ros_host::splitNames("a b,c ,d"), (V{"a", "b", "c", "d"}));
}

struct BadPluginList {
  std::vector<std::string> requested;
  std::string message;  ///< a part of the error
};

class SplitDeploymentBadPlugins : public ::testing::TestWithParam<BadPluginList> {};

TEST_P(SplitDeploymentBadPlugins, AreErrorsNamingThePlugin) {
  try {
    ros_host::hostedPlugins(aidedPipeline(), kFilter, GetParam().requested);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("aided.yaml"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    SplitDeployment, SplitDeploymentBadPlugins,
    ::testing::Values(BadPluginList{{"ins_gnss"},
                                    "plugin 'ins_gnss' is not in the pipeline (its plugins: "
                                    "ins_gnss_lidar, ins_gnss_fi, ndt, fdie, integrity)"},
                      BadPluginList{
                          {"ins_gnss_fi", "ndt"},
                          "plugin 'ndt' is a ins_ndt_fdie::NdtMatcher, not of the INS/GNSS filter "
                          "nodelet's kind (ins_ndt_fdie::InsGnssFilter)"},
                      BadPluginList{{"sensors"}, "plugin 'sensors' is not in the pipeline"}));

}  // namespace
}  // namespace ins_ndt_fdie
