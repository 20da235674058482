/** @brief A KinematicTrajectory through reference epochs (C2 cubic splines). */
#pragma once

#include "kinematic_trajectory.h"

#include <ins_ndt_fdie/geodesy.h>
#include <ins_ndt_fdie/trajectory.h>

#include <vector>

namespace ins_ndt_fdie::sim {

/**
 * Natural cubic interpolating spline of one scalar over strictly increasing knots (any
 * spacing): C2, passes through every sample, exact for straight lines (zero second derivative
 * at both ends). Outside the knots (strictly) the value is clamped to the end samples with
 * zero derivatives.
 */
class NaturalCubicSpline {
 public:
  /** Throws std::invalid_argument with fewer than 2 knots, non-increasing or non-finite input. */
  NaturalCubicSpline(std::vector<double> knots, std::vector<double> values);

  struct Evaluation {
    double value = 0.0, first = 0.0, second = 0.0;  ///< f, df/dt, d²f/dt²
  };
  Evaluation evaluate(double t) const;
  double startTime() const { return knots_.front(); }
  double endTime() const { return knots_.back(); }

 private:
  std::vector<double> knots_, values_;
  std::vector<double> second_derivatives_;  ///< at the knots (0 at both ends)
};

/**
 * The motion of a reference trajectory (e.g. an INS export at 1 Hz) as a smooth kinematic
 * trajectory, so that an IMU can be generated from it: ENU position in `datum` and the
 * attitude as Z-Y-X Euler angles of body FLU in ENU (yaw unwrapped over the whole drive) are
 * each a natural cubic spline through the epochs. Velocity and acceleration are the analytic
 * derivatives of the position spline, the body rates the analytic map of the Euler-angle rates,
 * so it works at rest (unlike SplineTrajectory, the attitude does not follow the velocity) and
 * reproduces the reference's own side slip and boresight. The reference attitude is relative
 * to the local level at each epoch; it is used as attitude in the datum's ENU axes (their
 * difference is the meridian convergence, 0.03 deg per 3.6 km). Needs >= 2 epochs with
 * finite, strictly increasing times, finite positions and roll/pitch/heading (else
 * std::invalid_argument naming the epoch). Times outside the span are clamped to its ends.
 */
class ReferenceTrajectory : public KinematicTrajectory {
 public:
  ReferenceTrajectory(const Trajectory& reference, const Datum& datum);
  TrajectorySample at(Time t) const override;
  Time startTime() const override { return position_[0].startTime(); }
  Time endTime() const override { return position_[0].endTime(); }

 private:
  std::vector<NaturalCubicSpline> position_;  ///< east, north, up [m]
  std::vector<NaturalCubicSpline> euler_;     ///< yaw (unwrapped), pitch, roll [rad], ENU/FLU
};

}  // namespace ins_ndt_fdie::sim
