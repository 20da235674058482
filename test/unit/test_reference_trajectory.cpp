/** @brief ReferenceTrajectory: cubic splines through 1 Hz epochs against analytic motions. */
#include <gtest/gtest.h>

#include <ins_ndt_fdie/attitude.h>

#include <cmath>

#include <imu_generator.h>
#include <reference_trajectory.h>

using namespace ins_ndt_fdie;
using namespace ins_ndt_fdie::sim;

namespace {

const Geodetic kDatum{22.3012, 114.1790, 3.5};

/** Epochs of a trajectory every `step_s`, as an INS export writes them (geodetic, NED Euler). */
Trajectory sampleAsReference(const KinematicTrajectory& motion, const Datum& datum, double step_s) {
  Trajectory records;
  for (double t = motion.startTime(); t <= motion.endTime() + 1e-9; t += step_s) {
    const TrajectorySample s = motion.at(t);
    TrajectoryRecord r;
    r.time_s = t;
    r.position = datum.toGeodetic(s.position_enu_m);
    r.vel_east_mps = s.velocity_enu_mps.x();
    r.vel_north_mps = s.velocity_enu_mps.y();
    r.vel_up_mps = s.velocity_enu_mps.z();
    const EulerNedDeg e = eulerNedFromEnuFlu(s.q_enu_from_flu);
    r.roll_deg = e.roll_deg, r.pitch_deg = e.pitch_deg, r.heading_deg = e.heading_deg;
    records.push_back(r);
  }
  return records;
}

double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Eigen::AngleAxisd(a.inverse() * b).angle();
}

/** A level circle with a rolling and pitching body (attitude not along the velocity). */
class WobblingCircle : public KinematicTrajectory {
 public:
  TrajectorySample at(Time t) const override {
    TrajectorySample s = circle_.at(t);
    const double yaw = std::atan2(s.velocity_enu_mps.y(), s.velocity_enu_mps.x());
    const double roll = 0.05 * std::sin(0.3 * t), pitch = 0.03 * std::cos(0.2 * t);
    s.q_enu_from_flu = quaternionFromYawPitchRollEnu(yaw, pitch, roll);
    const double roll_rate = 0.015 * std::cos(0.3 * t), pitch_rate = -0.006 * std::sin(0.2 * t);
    const double yaw_rate = 0.2;
    s.angular_rate_flu_radps =
        Eigen::Vector3d(roll_rate - yaw_rate * std::sin(pitch),
                        pitch_rate * std::cos(roll) + yaw_rate * std::sin(roll) * std::cos(pitch),
                        -pitch_rate * std::sin(roll) + yaw_rate * std::cos(roll) * std::cos(pitch));
    return s;
  }
  Time startTime() const override { return 0.0; }
  Time endTime() const override { return 60.0; }

 private:
  // 50 m radius at 10 m/s: 0.2 rad/s, heading crosses north (0/360 deg) several times.
  ConstantRateTurnTrajectory circle_{0.0, 60.0, {10.0, -20.0, 0.0}, 50.0, 10.0, 0.3, true};
};

}  // namespace

TEST(NaturalCubicSpline, ReproducesAStraightLineOnUnevenKnots) {
  const std::vector<double> knots = {0.0, 0.7, 1.0, 2.5, 3.1, 5.0};
  std::vector<double> values;
  for (double t : knots) values.push_back(2.0 - 1.5 * t);
  const NaturalCubicSpline spline(knots, values);
  for (double t = 0.0; t <= 5.0; t += 0.05) {
    const NaturalCubicSpline::Evaluation e = spline.evaluate(t);
    EXPECT_NEAR(e.value, 2.0 - 1.5 * t, 1e-12);
    if (t > 0.0 && t < 5.0) {
      EXPECT_NEAR(e.first, -1.5, 1e-12);
      EXPECT_NEAR(e.second, 0.0, 1e-12);
    }
  }
}

TEST(NaturalCubicSpline, PassesThroughSamplesAndIsC2) {
  std::vector<double> knots, values;
  for (int i = 0; i <= 20; ++i) {
    knots.push_back(i + 0.1 * (i % 3));
    values.push_back(std::sin(0.4 * knots.back()) + 0.1 * (i % 2));
  }
  const NaturalCubicSpline spline(knots, values);
  for (size_t i = 0; i < knots.size(); ++i)
    EXPECT_NEAR(spline.evaluate(knots[i]).value, values[i], 1e-12) << i;
  for (size_t i = 1; i + 1 < knots.size(); ++i) {  // continuity of f, f', f'' across knots
    const auto left = spline.evaluate(knots[i] - 1e-9), right = spline.evaluate(knots[i] + 1e-9);
    EXPECT_NEAR(left.value, right.value, 1e-7);
    EXPECT_NEAR(left.first, right.first, 1e-7);
    EXPECT_NEAR(left.second, right.second, 1e-6);
  }
  // Natural ends, clamped outside.
  EXPECT_NEAR(spline.evaluate(knots.front() + 1e-9).second, 0.0, 1e-6);
  EXPECT_NEAR(spline.evaluate(knots.back() - 1e-9).second, 0.0, 1e-6);
  EXPECT_EQ(spline.evaluate(-5.0).value, values.front());
  EXPECT_EQ(spline.evaluate(50.0).first, 0.0);
}

TEST(NaturalCubicSpline, RejectsBadKnots) {
  EXPECT_THROW(NaturalCubicSpline({0.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(NaturalCubicSpline({0.0, 1.0, 1.0}, {1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(NaturalCubicSpline({0.0, 1.0}, {1.0, NAN}), std::invalid_argument);
  EXPECT_THROW(NaturalCubicSpline({0.0, 1.0}, {1.0}), std::invalid_argument);
}

TEST(ReferenceTrajectory, ReproducesAStraightLineSampledAt1Hz) {
  const Datum datum = Datum::fromOrigin(kDatum);
  const StraightLineTrajectory line(100.0, 160.0, {5.0, -3.0, 1.0}, 0.7, 0.02, -0.01, 8.0, 0.0);
  const ReferenceTrajectory reference(sampleAsReference(line, datum, 1.0), datum);
  EXPECT_DOUBLE_EQ(reference.startTime(), 100.0);
  EXPECT_DOUBLE_EQ(reference.endTime(), 160.0);
  for (double t = 100.05; t < 160.0; t += 0.37) {
    const TrajectorySample truth = line.at(t), s = reference.at(t);
    // The geodetic round trip of the samples is exact to ~1e-9 m.
    EXPECT_LT((s.position_enu_m - truth.position_enu_m).norm(), 1e-6) << t;
    EXPECT_LT((s.velocity_enu_mps - truth.velocity_enu_mps).norm(), 1e-6) << t;
    EXPECT_LT(s.acceleration_enu_mps2.norm(), 1e-6) << t;
    EXPECT_LT(angleBetween(s.q_enu_from_flu, truth.q_enu_from_flu), 1e-9) << t;
    EXPECT_LT(s.angular_rate_flu_radps.norm(), 1e-9) << t;
  }
}

TEST(ReferenceTrajectory, WorksAtRestWithAnyAttitude) {
  const Datum datum = Datum::fromOrigin(kDatum);
  const StraightLineTrajectory parked(0.0, 30.0, {1.0, 2.0, 0.5}, -2.5, 0.04, 0.03, 0.0, 0.0);
  const ReferenceTrajectory reference(sampleAsReference(parked, datum, 1.0), datum);
  for (double t = 0.0; t <= 30.0; t += 0.5) {
    const TrajectorySample s = reference.at(t);
    EXPECT_LT(s.velocity_enu_mps.norm(), 1e-6);
    EXPECT_LT(angleBetween(s.q_enu_from_flu, parked.at(t).q_enu_from_flu), 1e-9);
    EXPECT_LT(s.angular_rate_flu_radps.norm(), 1e-9);
  }
}

TEST(ReferenceTrajectory, ReproducesACircleSampledAt1HzAcrossHeadingWrap) {
  const Datum datum = Datum::fromOrigin(kDatum);
  const WobblingCircle circle;
  const Trajectory records = sampleAsReference(circle, datum, 1.0);
  const ReferenceTrajectory reference(records, datum);
  // Through every sample, exactly.
  for (const TrajectoryRecord& r : records) {
    const TrajectorySample s = reference.at(r.time_s);
    EXPECT_LT((s.position_enu_m - datum.toEnu(r.position)).norm(), 1e-9);
    EXPECT_LT(angleBetween(s.q_enu_from_flu,
                           enuFluFromEulerNed({r.roll_deg, r.pitch_deg, r.heading_deg})),
              1e-9);
  }
  // Between the samples (away from the natural ends): the interpolation error of a cubic
  // spline, ~5/384 h^4 max|f''''| = 1 mm for R w^4 = 0.08 m/s^4, and its derivatives.
  for (double t = 10.05; t < 50.0; t += 0.13) {
    const TrajectorySample truth = circle.at(t), s = reference.at(t);
    EXPECT_LT((s.position_enu_m - truth.position_enu_m).norm(), 2e-3) << t;
    EXPECT_LT((s.velocity_enu_mps - truth.velocity_enu_mps).norm(), 1e-2) << t;
    EXPECT_LT((s.acceleration_enu_mps2 - truth.acceleration_enu_mps2).norm(), 0.04) << t;
    EXPECT_LT(angleBetween(s.q_enu_from_flu, truth.q_enu_from_flu), 1e-4) << t;
    EXPECT_LT((s.angular_rate_flu_radps - truth.angular_rate_flu_radps).norm(), 1e-3) << t;
  }
}

TEST(ReferenceTrajectory, RatesMatchNumericDerivatives) {
  const Datum datum = Datum::fromOrigin(kDatum);
  const ReferenceTrajectory reference(sampleAsReference(WobblingCircle(), datum, 1.0), datum);
  const double h = 1e-5;
  for (double t = 0.3; t < 59.5; t += 0.71) {
    const TrajectorySample before = reference.at(t - h), s = reference.at(t),
                           after = reference.at(t + h);
    const Eigen::Vector3d velocity = (after.position_enu_m - before.position_enu_m) / (2 * h);
    const Eigen::Vector3d acceleration =
        (after.velocity_enu_mps - before.velocity_enu_mps) / (2 * h);
    EXPECT_LT((velocity - s.velocity_enu_mps).norm(), 1e-6) << t;
    EXPECT_LT((acceleration - s.acceleration_enu_mps2).norm(), 1e-5) << t;
    // Body rate: q(t+h) = q(t) exp(w h / 2), w in body axes.
    const Eigen::AngleAxisd delta(before.q_enu_from_flu.inverse() * after.q_enu_from_flu);
    const Eigen::Vector3d rate = delta.axis() * delta.angle() / (2 * h);
    EXPECT_LT((rate - s.angular_rate_flu_radps).norm(), 1e-6) << t;
  }
}

TEST(ReferenceTrajectory, ImuOfTheSampledCircleMatchesTheAnalyticOne) {
  const Datum datum = Datum::fromOrigin(kDatum);
  const ConstantRateTurnTrajectory circle(0.0, 60.0, {0.0, 0.0, 0.0}, 50.0, 10.0, 0.0, false);
  const ReferenceTrajectory reference(sampleAsReference(circle, datum, 1.0), datum);
  const ImuGenerator generator(kDatum, ImuGeneratorParams::noiseFree(100.0));
  for (double t = 10.0; t < 50.0; t += 0.25) {
    const ImuSample expected = generator.idealSample(circle.at(t));
    const ImuSample got = generator.idealSample(reference.at(t));
    EXPECT_LT((got.specific_force_mps2 - expected.specific_force_mps2).norm(), 0.04) << t;
    EXPECT_LT((got.angular_rate_radps - expected.angular_rate_radps).norm(), 1e-3) << t;
  }
}

TEST(ReferenceTrajectory, RejectsEpochsWithoutAttitudeOrOutOfOrder) {
  const Datum datum = Datum::fromOrigin(kDatum);
  const StraightLineTrajectory line(0.0, 5.0, {0, 0, 0}, 0.0, 0.0, 0.0, 5.0, 0.0);
  Trajectory records = sampleAsReference(line, datum, 1.0);
  Trajectory no_attitude = records;
  no_attitude[2].heading_deg = TrajectoryRecord::kUnknown;
  EXPECT_THROW(ReferenceTrajectory(no_attitude, datum), std::invalid_argument);
  Trajectory out_of_order = records;
  std::swap(out_of_order[1], out_of_order[3]);
  EXPECT_THROW(ReferenceTrajectory(out_of_order, datum), std::invalid_argument);
  EXPECT_THROW(ReferenceTrajectory(Trajectory(records.begin(), records.begin() + 1), datum),
               std::invalid_argument);
}
