/** @brief Known-answer tests of trajectory interpolation, error statistics and the reports. */
#include <ins_ndt_fdie/evaluation.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <unistd.h>

namespace ins_ndt_fdie {
namespace {

/** gtest without gmock: a substring check that prints the whole text when it fails. */
::testing::AssertionResult hasText(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << part << "' not found in:\n" << text;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Geodetic kOrigin{22.3012, 114.1790, 10.0};

/** The point at (east, north, up) in the local ENU frame at `around`, via GeographicLib itself. */
Geodetic offsetEnu(const Geodetic& around, double east_m, double north_m, double up_m) {
  const GeographicLib::LocalCartesian local(around.latitude_deg, around.longitude_deg,
                                            around.height_m);
  Geodetic g;
  local.Reverse(east_m, north_m, up_m, g.latitude_deg, g.longitude_deg, g.height_m);
  return g;
}

TrajectoryRecord makeRecord(double time_s, const Geodetic& position, double vel_east_mps,
                            double vel_north_mps, double heading_deg) {
  TrajectoryRecord r;
  r.time_s = time_s;
  r.position = position;
  r.vel_east_mps = vel_east_mps;
  r.vel_north_mps = vel_north_mps;
  r.vel_up_mps = 0.0;
  r.roll_deg = r.pitch_deg = 0.0;
  r.heading_deg = heading_deg;
  return r;
}

/** 1 Hz reference driving at `speed_mps` toward `heading_deg` from kOrigin, epochs t = 0..n-1. */
Trajectory straightReference(size_t epochs, double speed_mps, double heading_deg) {
  const double rad = heading_deg * M_PI / 180.0;
  const double ve = speed_mps * std::sin(rad), vn = speed_mps * std::cos(rad);
  Trajectory reference;
  for (size_t i = 0; i < epochs; ++i) {
    const double t = static_cast<double>(i);
    reference.push_back(makeRecord(t, offsetEnu(kOrigin, ve * t, vn * t, 0.0), ve, vn,
                                   heading_deg));
  }
  return reference;
}

/** Estimate at the reference epochs, displaced by a constant offset in each epoch's own ENU. */
Trajectory offsetEstimate(const Trajectory& reference, double east_m, double north_m,
                          double up_m) {
  Trajectory estimate;
  for (const TrajectoryRecord& r : reference)
    estimate.push_back(makeRecord(r.time_s, offsetEnu(r.position, east_m, north_m, up_m), kNaN,
                                  kNaN, kNaN));
  return estimate;
}

EpochError errorWithEast(double east_m) {
  EpochError e;
  e.east_m = east_m;
  return e;
}

TEST(EvaluationKnownAnswer, EastGoingOffsetGivesAlongAndCross) {
  const Trajectory reference = straightReference(11, 10.0, 90.0);
  const SolutionEvaluation s =
      evaluateSolution("offset", reference, offsetEstimate(reference, 1.0, -2.0, 0.5));
  ASSERT_EQ(s.epochs.size(), 11u);
  EXPECT_EQ(s.outside_reference, 0u);
  for (const EpochError& e : s.epochs) {
    EXPECT_NEAR(e.east_m, 1.0, 1e-6);
    EXPECT_NEAR(e.north_m, -2.0, 1e-6);
    EXPECT_NEAR(e.up_m, 0.5, 1e-6);
    EXPECT_NEAR(e.along_m, 1.0, 1e-6);  // forward is east
    EXPECT_NEAR(e.cross_m, 2.0, 1e-6);  // south is to the right when driving east
    EXPECT_NEAR(e.horizontal_m, std::sqrt(5.0), 1e-6);
    EXPECT_NEAR(e.spatial_m, std::sqrt(5.25), 1e-6);
  }
  const ErrorStatistics& north = s.stat(ErrorComponent::kNorth);
  EXPECT_EQ(north.count, 11u);
  EXPECT_NEAR(north.min, 2.0, 1e-6);
  EXPECT_NEAR(north.max, 2.0, 1e-6);
  EXPECT_NEAR(north.mean, 2.0, 1e-6);
  EXPECT_NEAR(north.std, 0.0, 1e-6);
  EXPECT_NEAR(north.rmse, 2.0, 1e-6);
  EXPECT_NEAR(north.bias, -2.0, 1e-6);
  EXPECT_NEAR(s.stat(ErrorComponent::kCross).bias, 2.0, 1e-6);
  EXPECT_NEAR(s.stat(ErrorComponent::k3D).rmse, std::sqrt(5.25), 1e-6);
}

TEST(EvaluationKnownAnswer, NorthGoingOffsetGivesAlongAndCross) {
  const Trajectory reference = straightReference(5, 15.0, 0.0);
  const SolutionEvaluation s =
      evaluateSolution("north", reference, offsetEstimate(reference, 1.0, -2.0, 0.0));
  for (const EpochError& e : s.epochs) {
    EXPECT_NEAR(e.along_m, -2.0, 1e-6);  // behind
    EXPECT_NEAR(e.cross_m, 1.0, 1e-6);   // east is to the right when driving north
  }
}

TEST(EvaluationKnownAnswer, CourseWinsOverHeadingWhenMoving) {
  // Moving east while pointing north (crabbing): along/cross follow the velocity direction.
  Trajectory reference = straightReference(3, 10.0, 90.0);
  for (TrajectoryRecord& r : reference) r.heading_deg = 0.0;
  const SolutionEvaluation s =
      evaluateSolution("crab", reference, offsetEstimate(reference, 1.0, -2.0, 0.0));
  EXPECT_NEAR(s.epochs.front().along_m, 1.0, 1e-6);
  EXPECT_NEAR(s.epochs.front().cross_m, 2.0, 1e-6);
}

TEST(EvaluationKnownAnswer, HeadingUsedWhenStandingStill) {
  Trajectory reference = straightReference(3, 0.0, 0.0);
  for (TrajectoryRecord& r : reference) r.heading_deg = 90.0;
  SolutionEvaluation s =
      evaluateSolution("still", reference, offsetEstimate(reference, 1.0, -2.0, 0.0));
  EXPECT_NEAR(s.epochs.front().along_m, 1.0, 1e-6);
  EXPECT_NEAR(s.epochs.front().cross_m, 2.0, 1e-6);

  // Neither course nor heading: along/cross are unknown and left out of their statistics.
  for (TrajectoryRecord& r : reference) r.heading_deg = kNaN;
  s = evaluateSolution("blind", reference, offsetEstimate(reference, 1.0, -2.0, 0.0));
  EXPECT_TRUE(std::isnan(s.epochs.front().along_m));
  EXPECT_EQ(s.stat(ErrorComponent::kAlong).count, 0u);
  EXPECT_TRUE(std::isnan(s.stat(ErrorComponent::kAlong).rmse));
  EXPECT_NEAR(s.stat(ErrorComponent::k2D).rmse, std::sqrt(5.0), 1e-6);
}

TEST(EvaluationInterpolation, BetweenEpochsIsLinear) {
  const Trajectory reference = straightReference(3, 10.0, 90.0);
  TrajectoryRecord r;
  ASSERT_TRUE(interpolateTrajectory(reference, 0.25, 2.5, r));
  const Geodetic expected = offsetEnu(kOrigin, 2.5, 0.0, 0.0);
  const Eigen::Vector3d difference = enuDifference(expected, r.position);
  EXPECT_LT(difference.norm(), 1e-4);  // the lat/lon chord is micrometres off the ENU line
  EXPECT_DOUBLE_EQ(r.time_s, 0.25);
  EXPECT_NEAR(r.vel_east_mps, 10.0, 1e-9);

  Trajectory accelerating = reference;
  accelerating[1].vel_east_mps = 20.0;
  ASSERT_TRUE(interpolateTrajectory(accelerating, 0.75, 2.5, r));
  EXPECT_NEAR(r.vel_east_mps, 17.5, 1e-9);
}

TEST(EvaluationInterpolation, HeadingWrapsThroughNorth) {
  Trajectory reference = straightReference(2, 0.0, 0.0);
  reference[0].heading_deg = 359.0;
  reference[1].heading_deg = 1.0;
  TrajectoryRecord r;
  ASSERT_TRUE(interpolateTrajectory(reference, 0.5, 2.5, r));
  EXPECT_NEAR(r.heading_deg, 0.0, 1e-9);
  ASSERT_TRUE(interpolateTrajectory(reference, 0.25, 2.5, r));
  EXPECT_NEAR(r.heading_deg, 359.5, 1e-9);
  ASSERT_TRUE(interpolateTrajectory(reference, 0.75, 2.5, r));
  EXPECT_NEAR(r.heading_deg, 0.5, 1e-9);

  std::swap(reference[0].heading_deg, reference[1].heading_deg);  // 1° -> 359°
  ASSERT_TRUE(interpolateTrajectory(reference, 0.75, 2.5, r));
  EXPECT_NEAR(r.heading_deg, 359.5, 1e-9);
}

TEST(EvaluationInterpolation, NeverExtrapolates) {
  const Trajectory reference = straightReference(3, 10.0, 90.0);
  TrajectoryRecord r;
  EXPECT_FALSE(interpolateTrajectory(reference, -0.001, 2.5, r));
  EXPECT_FALSE(interpolateTrajectory(reference, 2.001, 2.5, r));
  EXPECT_FALSE(interpolateTrajectory(reference, kNaN, 2.5, r));
  EXPECT_FALSE(interpolateTrajectory({}, 0.0, 2.5, r));
  ASSERT_TRUE(interpolateTrajectory(reference, 0.0, 2.5, r));  // exact hits at both ends
  EXPECT_DOUBLE_EQ(r.position.longitude_deg, reference[0].position.longitude_deg);
  ASSERT_TRUE(interpolateTrajectory(reference, 2.0, 2.5, r));
  EXPECT_DOUBLE_EQ(r.position.longitude_deg, reference[2].position.longitude_deg);
}

TEST(EvaluationInterpolation, EstimateEpochsOutsideAreDroppedAndCounted) {
  const Trajectory reference = straightReference(11, 10.0, 90.0);
  Trajectory estimate = offsetEstimate(reference, 0.0, 1.0, 0.0);
  estimate.insert(estimate.begin(), makeRecord(-0.5, kOrigin, kNaN, kNaN, kNaN));
  estimate.push_back(makeRecord(10.5, kOrigin, kNaN, kNaN, kNaN));
  estimate.push_back(makeRecord(11.0, Geodetic{kNaN, 0.0, 0.0}, kNaN, kNaN, kNaN));
  const SolutionEvaluation s = evaluateSolution("partial", reference, estimate);
  EXPECT_EQ(s.estimate_epochs, 14u);
  EXPECT_EQ(s.epochs.size(), 11u);  // including the exact hits at t = 0 and t = 10
  EXPECT_EQ(s.outside_reference, 2u);
  EXPECT_EQ(s.invalid_estimate, 1u);
  EXPECT_NEAR(s.stat(ErrorComponent::kNorth).rmse, 1.0, 1e-6);
}

TEST(EvaluationInterpolation, GapsAreRejected) {
  Trajectory reference = straightReference(12, 10.0, 90.0);
  reference.erase(reference.begin() + 3, reference.begin() + 9);  // epochs 0,1,2,9,10,11
  TrajectoryRecord r;
  EXPECT_TRUE(interpolateTrajectory(reference, 1.5, 2.5, r));
  EXPECT_FALSE(interpolateTrajectory(reference, 5.0, 2.5, r));  // 7 s gap
  EXPECT_TRUE(interpolateTrajectory(reference, 5.0, 7.0, r));
  EXPECT_TRUE(interpolateTrajectory(reference, 9.0, 2.5, r));  // an epoch beside the gap

  const Trajectory estimate = offsetEstimate(straightReference(12, 10.0, 90.0), 0.0, 0.0, 0.0);
  const SolutionEvaluation s = evaluateSolution("gappy", reference, estimate);
  EXPECT_EQ(s.epochs.size(), 6u);
  EXPECT_EQ(s.outside_reference, 6u);
}

/** The record at `t` on a circle of `radius_m` around kOrigin, counter-clockwise from east. */
TrajectoryRecord onCircle(double radius_m, double speed_mps, double t) {
  const double angle = speed_mps / radius_m * t;
  const double ve = -speed_mps * std::sin(angle), vn = speed_mps * std::cos(angle);
  return makeRecord(
      t, offsetEnu(kOrigin, radius_m * std::cos(angle), radius_m * std::sin(angle), 0.0), ve, vn,
      std::atan2(ve, vn) * 180.0 / M_PI);
}

/** onCircle every `step_s` from `start_s` to `end_s`. */
Trajectory circle(double radius_m, double speed_mps, double step_s, double end_s,
                  double start_s = 0.0) {
  Trajectory records;
  for (int i = 0; start_s + i * step_s <= end_s + 1e-9; ++i)
    records.push_back(onCircle(radius_m, speed_mps, start_s + i * step_s));
  return records;
}

TEST(EvaluationEpochChoice, SparseReferenceIsEvaluatedAtItsOwnEpochs) {
  // A 10 Hz estimate exactly on a 20 m circle driven at 10 m/s (0.5 rad/s), against a 1 Hz
  // reference on the same circle. The chord between two reference epochs is off the arc by
  // the sagitta R (1 - cos(0.25)) = 0.622 m; between two estimate epochs by 6.2 mm.
  const Trajectory reference = circle(20.0, 10.0, 1.0, 30.0);
  const Trajectory estimate = circle(20.0, 10.0, 0.1, 30.0);
  EXPECT_NEAR(medianEpochInterval(reference), 1.0, 1e-12);
  EXPECT_NEAR(medianEpochInterval(estimate), 0.1, 1e-9);
  const double sagitta_1hz_m = 20.0 * (1.0 - std::cos(0.25));
  const double sagitta_10hz_m = 20.0 * (1.0 - std::cos(0.025));

  const SolutionEvaluation automatic = evaluateSolution("auto", reference, estimate);
  EXPECT_EQ(automatic.evaluated_at, EvaluationEpochs::kReference);
  EXPECT_EQ(automatic.epochs.size(), reference.size());
  EXPECT_EQ(automatic.reference_epochs, reference.size());
  EXPECT_EQ(automatic.estimate_epochs, estimate.size());
  EXPECT_EQ(automatic.outside_estimate, 0u);
  for (size_t i = 0; i < reference.size(); ++i)
    EXPECT_DOUBLE_EQ(automatic.epochs[i].time_s, reference[i].time_s);
  // The estimate's epochs hit the reference's (t = 0, 1, ...), up to the float steps of i * 0.1.
  EXPECT_LT(automatic.stat(ErrorComponent::k2D).max, 1e-3);
  EXPECT_LT(automatic.stat(ErrorComponent::k2D).max, 0.1 * sagitta_10hz_m);

  EvaluationOptions at_estimate;
  at_estimate.epochs = EvaluationEpochs::kEstimate;
  const SolutionEvaluation old_way = evaluateSolution("estimate", reference, estimate, at_estimate);
  EXPECT_EQ(old_way.evaluated_at, EvaluationEpochs::kEstimate);
  EXPECT_EQ(old_way.epochs.size(), estimate.size());
  // Worst at the middle between reference epochs: the whole sagitta, inward (radial).
  EXPECT_NEAR(old_way.stat(ErrorComponent::k2D).max, sagitta_1hz_m, 1e-3);
  EXPECT_NEAR(old_way.stat(ErrorComponent::kCross).max, sagitta_1hz_m, 1e-3);
  // The chord's uniform pace differs from the arc's by up to 4.0 cm along track (f = 0.2, 0.8).
  EXPECT_NEAR(old_way.stat(ErrorComponent::kAlong).max, 0.0405, 1e-3);

  // Offset reference epochs (t = 0.45, 1.45, ...): the estimate is interpolated over its own
  // 0.1 s chords, at most its 6.2 mm sagitta away from the arc.
  const Trajectory shifted = circle(20.0, 10.0, 1.0, 29.45, 0.45);
  const SolutionEvaluation between = evaluateSolution("between", shifted, estimate);
  EXPECT_EQ(between.evaluated_at, EvaluationEpochs::kReference);
  EXPECT_EQ(between.epochs.size(), shifted.size());
  EXPECT_LE(between.stat(ErrorComponent::k2D).max, sagitta_10hz_m + 1e-4);
  EXPECT_GT(between.stat(ErrorComponent::k2D).max, 0.5 * sagitta_10hz_m);
}

TEST(EvaluationEpochChoice, EstimateGapsAreNotBridged) {
  const Trajectory reference = circle(20.0, 10.0, 1.0, 30.0);
  Trajectory estimate = circle(20.0, 10.0, 0.1, 30.0);
  // No estimate in (10.05, 13.95): reference epochs 11, 12, 13 are dropped and counted.
  estimate.erase(std::remove_if(estimate.begin(), estimate.end(),
                                [](const TrajectoryRecord& r) {
                                  return r.time_s > 10.05 && r.time_s < 13.95;
                                }),
                 estimate.end());
  estimate.push_back(makeRecord(31.0, Geodetic{kNaN, 0.0, 0.0}, kNaN, kNaN, kNaN));
  const SolutionEvaluation s = evaluateSolution("gappy", reference, estimate);
  EXPECT_EQ(s.evaluated_at, EvaluationEpochs::kReference);
  EXPECT_EQ(s.outside_estimate, 3u);
  EXPECT_EQ(s.invalid_estimate, 1u);
  EXPECT_EQ(s.epochs.size(), reference.size() - 3);
  for (const EpochError& e : s.epochs) EXPECT_TRUE(e.time_s < 10.5 || e.time_s > 13.5);
  EXPECT_LT(s.stat(ErrorComponent::k2D).max, 1e-3);

  EvaluationOptions bridge;
  bridge.max_estimate_gap_s = 5.0;  // an explicit limit bridges the 4 s gap (along the chord)
  const SolutionEvaluation bridged = evaluateSolution("bridged", reference, estimate, bridge);
  EXPECT_EQ(bridged.outside_estimate, 0u);
  EXPECT_GT(bridged.stat(ErrorComponent::k2D).max, 1.0);
}

TEST(EvaluationEpochChoice, DenseReferenceKeepsTheEstimateEpochs) {
  // The simulator's case: 100 Hz truth, 10 Hz estimate. Also equal rates (GNSS only at 1 Hz).
  const Trajectory truth = circle(20.0, 10.0, 0.01, 10.0);
  const Trajectory estimate = circle(20.0, 10.0, 0.1, 10.0);
  const SolutionEvaluation dense = evaluateSolution("dense", truth, estimate);
  EXPECT_EQ(dense.evaluated_at, EvaluationEpochs::kEstimate);
  EXPECT_EQ(dense.epochs.size(), estimate.size());
  EXPECT_LT(dense.stat(ErrorComponent::k2D).max, 1e-3);
  const Trajectory reference = circle(20.0, 10.0, 1.0, 10.0);
  const SolutionEvaluation same_rate = evaluateSolution("1 Hz", reference, reference);
  EXPECT_EQ(same_rate.evaluated_at, EvaluationEpochs::kEstimate);
  const std::string md = reportMarkdown({"t", "", "", {dense, same_rate}, {}});
  EXPECT_TRUE(hasText(md, "Epochs evaluated: 101 of 101 (0 outside"));
  EvaluationOptions at_reference;
  at_reference.epochs = EvaluationEpochs::kReference;
  const SolutionEvaluation forced = evaluateSolution("forced", reference, estimate, at_reference);
  EXPECT_EQ(forced.epochs.size(), reference.size());
  const std::string forced_md = reportMarkdown({"t", "", "", {forced}, {}});
  EXPECT_TRUE(hasText(forced_md, "Epochs evaluated: 11 of 11 reference epochs, the estimate "
                                 "(101 epochs) interpolated to them (0 outside"));
  EXPECT_TRUE(hasText(reportJson({"t", "", "", {forced}, {}}), "\"evaluated_at\": \"reference\""));
}

TEST(EvaluationErrors, NonOverlapNamesBothSpans) {
  const Trajectory reference = straightReference(11, 10.0, 90.0);
  Trajectory estimate = offsetEstimate(reference, 0, 0, 0);
  for (TrajectoryRecord& r : estimate) r.time_s += 20.0;
  try {
    evaluateSolution("late", reference, estimate);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(hasText(e.what(), "estimate 'late' [20.000, 30.000] does not overlap the "
                                    "reference [0.000, 10.000]"));
  }
}

TEST(EvaluationErrors, EmptyOrUnorderedInputsAreClearErrors) {
  const Trajectory reference = straightReference(3, 10.0, 90.0);
  try {
    evaluateSolution("none", reference, {});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(hasText(e.what(), "estimate 'none' is empty"));
  }
  try {
    evaluateSolution("any", {}, reference);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(hasText(e.what(), "reference trajectory is empty"));
  }
  Trajectory unordered = reference;
  std::swap(unordered[1], unordered[2]);
  EXPECT_THROW(evaluateSolution("any", unordered, reference), std::runtime_error);
}

TEST(EvaluationStatistics, KnownSeries) {
  const ErrorStatistics s = computeStatistics({errorWithEast(3.0), errorWithEast(-4.0)},
                                              ErrorComponent::kEast);
  EXPECT_EQ(s.count, 2u);
  EXPECT_DOUBLE_EQ(s.min, 3.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.mean, 3.5);
  EXPECT_DOUBLE_EQ(s.std, 0.5);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(s.bias, -0.5);

  const ErrorStatistics none = computeStatistics({}, ErrorComponent::kEast);
  EXPECT_EQ(none.count, 0u);
  EXPECT_TRUE(std::isnan(none.rmse));
  EXPECT_STREQ(toString(ErrorComponent::kCross), "Cross");
  EXPECT_STREQ(toString(ErrorComponent::k3D), "3D");
}

TEST(EvaluationStatistics, ImprovementPercent) {
  EXPECT_DOUBLE_EQ(improvementPercent(1.0, 0.89), 11.0);
  EXPECT_DOUBLE_EQ(improvementPercent(0.5, 1.5), -200.0);
  EXPECT_DOUBLE_EQ(improvementPercent(2.0, 2.0), 0.0);
  EXPECT_TRUE(std::isnan(improvementPercent(0.0, 1.0)));
  EXPECT_TRUE(std::isnan(improvementPercent(kNaN, 1.0)));
}

/** Baseline with 2 m north errors, a candidate with 1 m, and along/cross unknown for it. */
EvaluationReport twoSolutionReport() {
  Trajectory reference = straightReference(5, 10.0, 90.0);
  EvaluationReport report;
  report.title = "Table \"4\"\nurban";
  report.reference_path = "ref.csv";
  report.baseline = "INS/GNSS";
  report.solutions.push_back(
      evaluateSolution("INS/GNSS", reference, offsetEstimate(reference, 0.0, 2.0, 0.0)));
  for (TrajectoryRecord& r : reference) r.vel_east_mps = r.heading_deg = kNaN;
  report.solutions.push_back(
      evaluateSolution("+FI", reference, offsetEstimate(reference, 0.0, 1.0, 0.0)));
  return report;
}

TEST(EvaluationReport, JsonHasKeysAndNullForNaN) {
  const std::string json = reportJson(twoSolutionReport());
  EXPECT_TRUE(hasText(json, "\"title\": \"Table \\\"4\\\"\\nurban\""));
  EXPECT_TRUE(hasText(json, "\"baseline\": \"INS/GNSS\""));
  EXPECT_TRUE(hasText(json, "\"solutions\": {"));
  EXPECT_TRUE(hasText(json, "\"+FI\": {"));
  EXPECT_TRUE(hasText(json, "\"outside_reference\": 0"));
  EXPECT_TRUE(hasText(json, "\"Along\": {\"min\": null"));
  EXPECT_TRUE(hasText(json, "\"improvement_percent\": {\"2D\": 0, \"3D\": 0}"));  // baseline
  const size_t candidate = json.find("\"+FI\"");
  const std::string improvement_key = "\"improvement_percent\": {\"2D\": ";
  const size_t improvement = json.find(improvement_key, candidate);
  ASSERT_NE(improvement, std::string::npos);
  EXPECT_NEAR(std::stod(json.substr(improvement + improvement_key.size())), 50.0, 1e-6);
  for (const char* key : {"\"E\"", "\"N\"", "\"U\"", "\"Cross\"", "\"2D\"", "\"3D\"",
                          "\"rmse\"", "\"bias\"", "\"count\"", "\"std\""})
    EXPECT_TRUE(hasText(json, key));
  EXPECT_FALSE(hasText(json, "nan"));
}

TEST(EvaluationReport, MarkdownHasTablesAndImprovement) {
  const std::string md = reportMarkdown(twoSolutionReport());
  EXPECT_TRUE(hasText(md, "| Position error (m) | E | N | U | Along | Cross | 2D | 3D |"));
  EXPECT_TRUE(hasText(md, "| RMSE | 0.000 | 2.000 | 0.000 | 0.000 | 2.000 | 2.000 | 2.000 |"));
  EXPECT_TRUE(hasText(md, "## Improvement over INS/GNSS"));
  EXPECT_TRUE(hasText(md, "| +FI | 1.000 | 1.000 | 50.0% | 50.0% |"));
  EXPECT_TRUE(hasText(md, "Epochs evaluated: 5 of 5"));
}

TEST(EvaluationReport, UnknownBaselineIsAnError) {
  EvaluationReport report = twoSolutionReport();
  report.baseline = "nope";
  EXPECT_THROW(reportMarkdown(report), std::invalid_argument);
}

TEST(EvaluationReport, WritesFilesAndNamesBadDirectory) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("test_evaluation_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  writeReport(twoSolutionReport(), (dir / "nested").string());
  EXPECT_TRUE(std::filesystem::exists(dir / "nested" / "report.md"));
  EXPECT_TRUE(std::filesystem::exists(dir / "nested" / "report.json"));
  EXPECT_EQ(errorsCsvFileName("INS/GNSS"), "errors_INS_GNSS.csv");
  std::ifstream csv(dir / "nested" / "errors_INS_GNSS.csv");
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_EQ(header, "time_s,east_m,north_m,up_m,along_m,cross_m,horizontal_m,spatial_m");
  EXPECT_TRUE(hasText(first, "0.000000,"));

  const std::string blocked = (dir / "nested" / "report.md" / "sub").string();
  try {
    writeReport(twoSolutionReport(), blocked);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(hasText(e.what(), blocked));
  }
  std::filesystem::remove_all(dir);
}


TEST(EvaluationCommonEpochs, EveryRowOnTheEpochsAllSolutionsCover) {
  // Solution a covers the whole drive 1 m north; b has a 5 s gap (its worst part, say) and
  // is 3 m north elsewhere: on common epochs both rows leave the gap out, and each solution's
  // own row reports its availability.
  const Trajectory reference = straightReference(21, 10.0, 90.0);
  const Trajectory a = offsetEstimate(reference, 0.0, 1.0, 0.0);
  Trajectory b;
  for (const TrajectoryRecord& r : offsetEstimate(reference, 0.0, 3.0, 0.0))
    if (r.time_s < 8.0 || r.time_s > 12.0) b.push_back(r);
  const CommonEpochEvaluation common =
      evaluateOnCommonEpochs(reference, {{"a", a}, {"b", b}});
  EXPECT_EQ(common.reference_epochs, 21u);
  EXPECT_EQ(common.common_epochs, 16u);  // 8..12 s lie in b's gap (more than 2.5 intervals)
  ASSERT_EQ(common.common.size(), 2u);
  EXPECT_EQ(common.available[0].epochs.size(), 21u);
  EXPECT_EQ(common.available[1].epochs.size(), 16u);
  for (const SolutionEvaluation& s : common.common) EXPECT_EQ(s.epochs.size(), 16u);
  EXPECT_NEAR(common.common[0].stat(ErrorComponent::kNorth).rmse, 1.0, 1e-6);
  EXPECT_NEAR(common.common[1].stat(ErrorComponent::kNorth).rmse, 3.0, 1e-6);
  const std::string md = commonEpochsMarkdown(common);
  EXPECT_NE(md.find("16 of 21 reference epochs"), std::string::npos) << md;
  EXPECT_NE(md.find("| b | 0.000 | 3.000 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 16 | 76.2% |"), std::string::npos) << md;
  EXPECT_NE(commonEpochsJson(common).find("\"common_epochs\": 16"), std::string::npos);
}

TEST(EvaluationCommonEpochs, DisjointSolutionsAreAnError) {
  const Trajectory reference = straightReference(21, 10.0, 90.0);
  Trajectory early, late;
  for (const TrajectoryRecord& r : offsetEstimate(reference, 0.0, 0.0, 0.0))
    (r.time_s < 10.0 ? early : late).push_back(r);
  EXPECT_THROW(evaluateOnCommonEpochs(reference, {{"early", early}, {"late", late}}),
               std::runtime_error);
  EXPECT_EQ(commonEpochsMarkdown(CommonEpochEvaluation{}), "");
  EXPECT_EQ(commonEpochsJson(CommonEpochEvaluation{}), "null");
}

}  // namespace
}  // namespace ins_ndt_fdie
