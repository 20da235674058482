/** @brief Adapter: the route's vehicle truth as a KinematicTrajectory for IMU/GNSS generators. */
#pragma once

#include "kinematic_trajectory.h"
#include "route.h"

namespace ins_ndt_fdie::sim {

/** The same truth in the generators' form (time shifted by `time_offset_s`). */
TrajectorySample toTrajectorySample(const VehicleState& state, double time_offset_s = 0.0);

/**
 * Route::stateAt() behind the KinematicTrajectory interface, so ImuGenerator and
 * GnssGenerator run on the scenario's drive. `time_offset_s` maps route time (0 at the
 * scenario start) to output time (e.g. a bag epoch): output t = route t + offset.
 * Holds a reference: the Route (e.g. Simulation::route()) must outlive it.
 */
class RouteTrajectory : public KinematicTrajectory {
 public:
  explicit RouteTrajectory(const Route& route, double time_offset_s = 0.0)
      : route_(route), time_offset_s_(time_offset_s) {}
  TrajectorySample at(Time t) const override {
    return toTrajectorySample(route_.stateAt(t - time_offset_s_), time_offset_s_);
  }
  Time startTime() const override { return time_offset_s_; }
  Time endTime() const override { return time_offset_s_ + route_.duration(); }

 private:
  const Route& route_;
  double time_offset_s_;
};

}  // namespace ins_ndt_fdie::sim
