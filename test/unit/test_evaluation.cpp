/** @brief Known-answer tests of the along/cross-track errors, interpolation and epoch choice. */
#include "evaluation_test_support.h"

#include <gtest/gtest.h>

namespace ins_ndt_fdie {
namespace {

using namespace evaluation_test;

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
  return makeRecord(t,
                    offsetEnu(kOrigin, radius_m * std::cos(angle), radius_m * std::sin(angle), 0.0),
                    ve, vn, std::atan2(ve, vn) * 180.0 / M_PI);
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
  EXPECT_TRUE(hasText(forced_md,
                      "Epochs evaluated: 11 of 11 reference epochs, the estimate "
                      "(101 epochs) interpolated to them (0 outside"));
  EXPECT_TRUE(hasText(reportJson({"t", "", "", {forced}, {}}), "\"evaluated_at\": \"reference\""));
}
}  // namespace
}  // namespace ins_ndt_fdie
