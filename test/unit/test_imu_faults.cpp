/**
 * @brief IMU faults in the INS/GNSS filter: the flat-top (saturation) detector's known
 * answers, and a turning drive through a 5 s IMU gap and through 1 s of a clipped
 * accelerometer. Without the gap noise the filter leaves the gap with a covariance that knows
 * nothing of the missing motion, the adaptive GNSS noise scale takes the INS error for GNSS
 * noise and the solution drifts off; with it the fixes pull the solution back.
 */
#include "gnss_generator.h"
#include "imu_flat_top_detector.h"
#include "imu_generator.h"
#include "ins_gnss_core.h"
#include "reference_trajectory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace ins_ndt_fdie {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Geodetic kOrigin{22.99, 120.22, 40.0};

// ---------------------------------------------------------------------------------------------
// The detector.

struct FlatTopCase {
  const char* name;
  double constant_z;       ///< value held on z from 1 s on (the other axes stay noisy)
  double held_for_s;       ///< how long it is held
  bool stationary;         ///< what the caller says about the vehicle
  double first_flagged_s;  ///< expected time of the first saturated sample (< 0: none)
};

class FlatTopTest : public ::testing::TestWithParam<FlatTopCase> {};

TEST_P(FlatTopTest, FlagsOnlyLastingRunsOfOneNonZeroValue) {
  const FlatTopCase& c = GetParam();
  ins::ImuFlatTopDetector detector(0.2);
  double first_flagged = -1.0;
  for (int k = 0; k <= 300; ++k) {  // 100 Hz, 3 s
    const double t = 0.01 * k;
    const double wobble = 0.01 * std::sin(1.3 * k);  // never repeats
    Eigen::Vector3d f(0.1 + wobble, -0.2 + wobble, 9.8 + wobble);
    const Eigen::Vector3d w(0.01 + wobble, 0.02 - wobble, 0.1 + wobble);
    if (t >= 1.0 && t < 1.0 + c.held_for_s - 1e-9) f.z() = c.constant_z;
    if (detector.saturated(t, f, w, c.stationary) && first_flagged < 0.0) first_flagged = t;
  }
  if (c.first_flagged_s < 0.0) {
    EXPECT_LT(first_flagged, 0.0) << c.name;
  } else {
    EXPECT_NEAR(first_flagged, c.first_flagged_s, 0.011) << c.name;  // within a sample
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, FlatTopTest,
    ::testing::Values(FlatTopCase{"clipped_1s", 8.0, 1.0, false, 1.2},
                      FlatTopCase{"sample_and_hold_70ms", 9.81, 0.07, false, -1.0},
                      FlatTopCase{"clipped_while_stationary", 8.0, 1.0, true, -1.0},
                      FlatTopCase{"zero_axis", 0.0, 1.0, false, -1.0},
                      FlatTopCase{"no_run", 9.8, 0.0, false, -1.0}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(FlatTopTest, ASteadySignalOnEveryAxisIsNotAFlatTop) {
  ins::ImuFlatTopDetector detector(0.2);  // a noise-free IMU on a straight road
  for (int k = 0; k < 100; ++k)
    EXPECT_FALSE(detector.saturated(0.01 * k, Eigen::Vector3d(0.0, 0.0, 9.8),
                                    Eigen::Vector3d(1e-5, 0.0, 3e-5), false));
}

TEST(FlatTopTest, ZeroDurationNeverFlags) {
  ins::ImuFlatTopDetector detector(0.0);
  for (int k = 0; k < 100; ++k)
    EXPECT_FALSE(detector.saturated(0.01 * k, Eigen::Vector3d(0.01 * k, 0, 8),
                                    Eigen::Vector3d(0, 0, 1), false));
}

// ---------------------------------------------------------------------------------------------
// The filter through the faults.

/** 80 s of slalom: heading 0.5 sin(2 pi t / 10) rad (up to 18 deg/s) at 10 +- 2 m/s (period
 *  7 s), integrated at 100 Hz and sampled at 10 Hz. Over a 5 s gap the rates change sign, so
 *  rates interpolated across it describe a motion the car did not make. */
Trajectory slalom() {
  Trajectory epochs;
  const double m_per_deg_lat = 110760.0;
  const double m_per_deg_lon = 111320.0 * std::cos(kOrigin.latitude_deg * kPi / 180.0);
  double east = 0.0, north = 0.0;
  for (int k = 0; k <= 8000; ++k) {
    const double t = 0.01 * k;
    const double heading = 0.5 * std::sin(2.0 * kPi * t / 10.0);
    const double speed = 10.0 + 2.0 * std::sin(2.0 * kPi * t / 7.0);
    if (k % 10 == 0) {
      TrajectoryRecord r;
      r.time_s = t;
      r.position = {kOrigin.latitude_deg + north / m_per_deg_lat,
                    kOrigin.longitude_deg + east / m_per_deg_lon, kOrigin.height_m};
      r.vel_east_mps = speed * std::sin(heading);
      r.vel_north_mps = speed * std::cos(heading);
      r.vel_up_mps = 0.0;
      r.roll_deg = r.pitch_deg = 0.0;
      r.heading_deg = std::fmod(heading * 180.0 / kPi + 360.0, 360.0);
      epochs.push_back(r);
    }
    east += 0.01 * speed * std::sin(heading);
    north += 0.01 * speed * std::cos(heading);
  }
  return epochs;
}

enum class ImuFault { kNone, kGap, kClipped };

struct FaultRun {
  double max_2d_after_m = 0.0;  ///< 10-25 s after the fault's end
  ins::FilterCounters counters;
  ins::ImuGapSummary gaps;
};

/** The fault from 30 s (gap: 5 s without samples; clipped: 1 s of z specific force at 8 m/s²,
 *  gravity is 9.8). Tactical IMU, 10 Hz fixes with the adaptive noise scale (as the shipped
 *  pipelines). The 2D error is taken from 10 s after the fault's end: the recovery window. */
FaultRun drive(ImuFault fault, const ins::InsGnssParams& params) {
  const Datum datum = Datum::fromOrigin(kOrigin);
  const sim::ReferenceTrajectory road(slalom(), datum);
  sim::ImuGeneratorParams imu_params;
  imu_params.seed = 11;
  const std::vector<ImuSample> imu =
      sim::ImuGenerator(kOrigin, imu_params).generate(road, 0.0, 75.0);
  sim::GnssGeneratorParams gnss_params;
  gnss_params.white_sigma_horizontal_m = 0.3;
  gnss_params.reported_sigma_horizontal_m = 0.3;
  gnss_params.seed = 12;
  const std::vector<sim::GnssEpoch> gnss =
      sim::GnssGenerator(kOrigin, gnss_params).generate(road, 0.0, 75.0);
  ins::InsGnssCore core(params);
  core.setDatum(kOrigin);
  core.initializeFromReference(road.at(0.0).navState());
  const double fault_end_s = fault == ImuFault::kGap ? 35.0 : 31.0;
  FaultRun run;
  size_t g = 0;
  for (ImuSample sample : imu) {
    while (g < gnss.size() && gnss[g].fix.t <= sample.t) {
      core.processGnssFix(gnss[g].fix);
      core.processGnssVelocity(gnss[g].velocity);
      ++g;
    }
    const bool in_fault = sample.t >= 30.0 && sample.t < fault_end_s;
    if (in_fault && fault == ImuFault::kGap) continue;
    if (in_fault && fault == ImuFault::kClipped)
      sample.specific_force_mps2.z() = std::min(sample.specific_force_mps2.z(), 8.0);
    core.processImu(sample);
    if (sample.t >= fault_end_s + 10.0 && sample.t <= fault_end_s + 25.0 && core.navState()) {
      const Eigen::Vector3d e = core.navState()->position_enu_m - road.at(sample.t).position_enu_m;
      run.max_2d_after_m = std::max(run.max_2d_after_m, e.head<2>().norm());
    }
  }
  run.counters = core.counters();
  run.gaps = core.imuGaps();
  return run;
}

ins::InsGnssParams shippedLikeParams() {
  ins::InsGnssParams p;
  p.imu_grade = "tactical";
  p.gnss_noise_scale_adaptive = true;
  p.gnss_position_test = "horizontal_vertical";
  p.imu_saturation_min_duration_s = 0.2;
  return p;
}

TEST(ImuFaultTest, AFiveSecondGapInflatesTheCovarianceAndTheFixesPullTheSolutionBack) {
  const FaultRun clean = drive(ImuFault::kNone, shippedLikeParams());
  const FaultRun gap = drive(ImuFault::kGap, shippedLikeParams());
  ins::InsGnssParams no_gap_noise = shippedLikeParams();
  no_gap_noise.imu_gap_velocity_noise_mps_per_sqrt_s = 0.0;
  no_gap_noise.imu_gap_roll_pitch_noise_deg_per_sqrt_s = 0.0;
  no_gap_noise.imu_gap_heading_noise_deg_per_sqrt_s = 0.0;
  const FaultRun without = drive(ImuFault::kGap, no_gap_noise);
  std::printf(
      "[ measured ] max 2D 10-25 s after a 5 s IMU gap in a slalom: clean %.2f m, "
      "gap noise %.2f m, no gap noise %.2f m\n",
      clean.max_2d_after_m, gap.max_2d_after_m, without.max_2d_after_m);
  EXPECT_EQ(gap.counters.imu_gaps, 1);
  EXPECT_NEAR(gap.gaps.longest_s, 5.0, 0.02);
  EXPECT_LT(gap.max_2d_after_m, 1.0);
  EXPECT_GT(without.max_2d_after_m, 2.0 * gap.max_2d_after_m);  // the fault this guards
}

TEST(ImuFaultTest, ClippedSamplesAreSkippedAndBridgedAsAGap) {
  const FaultRun clipped = drive(ImuFault::kClipped, shippedLikeParams());
  ins::InsGnssParams detector_off = shippedLikeParams();
  detector_off.imu_saturation_min_duration_s = 0.0;
  const FaultRun integrated = drive(ImuFault::kClipped, detector_off);
  std::printf(
      "[ measured ] max 2D 10-25 s after 1 s of z specific force clipped at 8 m/s²: "
      "skipped %.2f m (%ld samples), integrated %.2f m\n",
      clipped.max_2d_after_m, clipped.counters.imu_saturated_skipped, integrated.max_2d_after_m);
  EXPECT_GE(clipped.counters.imu_saturated_skipped, 75);  // 0.2..1 s of 100 Hz
  EXPECT_LE(clipped.counters.imu_saturated_skipped, 81);
  EXPECT_EQ(integrated.counters.imu_saturated_skipped, 0);
  EXPECT_LT(clipped.max_2d_after_m, 1.0);
  EXPECT_LT(clipped.max_2d_after_m, integrated.max_2d_after_m);
}

}  // namespace
}  // namespace ins_ndt_fdie
