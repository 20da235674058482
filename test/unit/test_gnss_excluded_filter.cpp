/** @brief The InsGnssFilter plugin as the integrity monitor's GNSS-excluded sub-filter
 * (gnss_fusion: alignment_only) and its GnssLockoutEvents. */
#include "ins_filter_test_support.h"

#include <gnss_generator.h>
#include <imu_generator.h>
#include <ins_ndt_fdie/gnss_lockout_event.h>
#include <ins_ndt_fdie/plugin_loader.h>
#include <kinematic_trajectory.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace ins_ndt_fdie {
namespace {

using ins_test::kDatum;
using mrpt::containers::yaml;

class Feeder : public mrpt::system::CObservable {
 public:
  void send(const mrpt::system::mrptEvent& e) const { publishEvent(e); }
};

class Sink : public mrpt::system::CObserver {
 public:
  std::vector<NavSolution> solutions;
  std::vector<GnssLockoutEvent> lockouts;

 protected:
  void OnEvent(const mrpt::system::mrptEvent& e) override {
    if (const auto* s = e.getAs<NavSolutionEvent>()) solutions.push_back(s->solution);
    if (const auto* l = e.getAs<GnssLockoutEvent>()) lockouts.push_back(*l);
  }
};

/** 30 s straight at 10 m/s, tactical IMU, 10 Hz open-sky GNSS (a 40 m jump east from 12 to
 *  17 s when `jump`), through one InsGnssFilter plugin with `params`. */
struct Drive {
  PluginBase::Ptr filter;
  Feeder feeder;
  Sink sink;
  size_t gnss_after_20s = 0;  ///< fixes and velocities from t = 20 s on

  Drive(const std::string& params, bool jump) {
    filter = createPlugin("ins_ndt_fdie::InsGnssFilter", "libins_ndt_fdie_ins_gnss_filter.so");
    PipelineContext context;
    context.datum.setIfUnset(kDatum);
    filter->initialize(yaml::FromText(params), context);
    filter->observeBegin(feeder);
    sink.observeBegin(*filter);
    const sim::StraightLineTrajectory line(0.0, 40.0, {0.0, 0.0, 0.0}, 0.3, 0.0, 0.0, 10.0, 0.0);
    sim::ImuGeneratorParams imu_params;
    imu_params.seed = 5;
    sim::GnssGeneratorParams gnss_params = ins_test::nominalGnss();
    gnss_params.seed = 6;
    if (jump) {
      sim::NlosEvent nlos;
      nlos.window = {12.0, 5.0};
      nlos.offset_enu_m = Eigen::Vector3d(40.0, 0.0, 0.0);
      gnss_params.scheduled_nlos = {nlos};
    }
    const std::vector<ImuSample> imu = sim::ImuGenerator(kDatum, imu_params).generate(line, 0, 30);
    const std::vector<sim::GnssEpoch> gnss =
        sim::GnssGenerator(kDatum, gnss_params).generate(line, 0, 30);
    size_t g = 0;
    for (const ImuSample& sample : imu) {
      for (; g < gnss.size() && gnss[g].fix.t <= sample.t; ++g) {
        feeder.send(GnssFixEvent(gnss[g].fix));
        feeder.send(GnssVelocityEvent(gnss[g].velocity));
        gnss_after_20s += gnss[g].fix.t >= 20.0 ? 2 : 0;
      }
      feeder.send(ImuEvent(sample));
    }
    filter->deliver(EndOfDataEvent(30.0));
  }
};

}  // namespace

TEST(GnssExcludedFilter, PublishesOnlyOnceGnssIsNoLongerFusedAndCountsWhatItSkips) {
  const Drive all("solution_name: fused\n", false);
  const Drive excluded(
      "solution_name: no_gnss\ngnss_fusion: alignment_only\ngnss_excluded_after_alignment_s: 20\n",
      false);
  ASSERT_FALSE(all.sink.solutions.empty());
  ASSERT_FALSE(excluded.sink.solutions.empty());
  const double aligned_t = all.sink.solutions.front().state.t;
  // 20 s after the alignment; epochs every 0.1 s of IMU time
  EXPECT_NEAR(excluded.sink.solutions.front().state.t, aligned_t + 20.0, 0.11);
  EXPECT_EQ(excluded.sink.solutions.front().solution, "no_gnss");
  // on the schedule of the fused filter's epochs (the integrity monitor pairs them by time)
  size_t same_time = 0;
  for (const NavSolution& s : all.sink.solutions)
    same_time += std::abs(s.state.t - excluded.sink.solutions.front().state.t) < 1e-9;
  EXPECT_EQ(same_time, 1u);
  // every fix and velocity from then on was skipped, within one epoch's pair
  const long skipped = std::stol(excluded.filter->health().values.at("gnss_not_fused"));
  const long expected = static_cast<long>(20.0 * (30.0 - aligned_t - 20.0)) + 0;
  EXPECT_NEAR(skipped, expected, 2.0);
  EXPECT_EQ(all.filter->health().values.count("gnss_not_fused"), 0u);
  // without GNSS for the last seconds, the covariance grows instead of settling
  const NavSolution& last_all = all.sink.solutions.back();
  const NavSolution& last_excluded = excluded.sink.solutions.back();
  EXPECT_GT(last_excluded.state.covariance(0, 0), 2.0 * last_all.state.covariance(0, 0));
}

TEST(GnssExcludedFilter, AJumpTheGateRejectsIsALockOutStartAndEnd) {
  // no re-admission within the jump: the lock-out lasts until the fixes agree again
  const Drive d("solution_name: fused\nfilter: {lockout_min_duration_s: 60}\n", true);
  ASSERT_EQ(d.sink.lockouts.size(), 2u);
  const GnssLockoutEvent& start = d.sink.lockouts[0];
  const GnssLockoutEvent& end = d.sink.lockouts[1];
  EXPECT_TRUE(start.started);
  EXPECT_EQ(start.kind, "gnss_position");
  EXPECT_EQ(start.source, d.filter->name());
  // the 5th rejected fix at 10 Hz: 0.4 s after the jump began; it ends with the first fix after
  EXPECT_NEAR(start.stamp_s, 12.4, 0.15);
  EXPECT_FALSE(end.started);
  EXPECT_NEAR(end.stamp_s, 17.0, 0.15);
  EXPECT_EQ(d.filter->health().values.at("gnss_lockouts"), "1");
  EXPECT_EQ(d.filter->health().values.at("gnss_locked_out"), "false");
}

}  // namespace ins_ndt_fdie
