/** @brief The simulator's entry point: a scenario's world, route, VLP-16 and truth products. */
#pragma once

#include "ray_caster.h"
#include "route.h"
#include "scenario.h"
#include "vlp16.h"
#include "world.h"

#include <memory>
#include <string>
#include <vector>

namespace ins_ndt_fdie::sim {

/**
 * Owns everything a run needs and hands out the products one by one, so a bag writer or a
 * live source can stream them. All times are seconds from the scenario start (t = 0).
 * Construction validates the scenario, including that the vehicle corridor along the route
 * is free of static solids (ConfigError naming the solid, the leg and the place).
 */
class Simulation {
 public:
  explicit Simulation(const Scenario& scenario);
  static Simulation fromFile(const std::string& scenario_path);

  const Scenario& scenario() const { return scenario_; }
  const World& world() const { return *world_; }
  const Route& route() const { return *route_; }
  const RayCaster& rayCaster() const { return *caster_; }
  const Vlp16Simulator& lidar() const { return lidar_; }
  double duration() const { return route_->duration(); }

  /** (a) Truth of the body frame every 1/rate_hz seconds (reference.csv; >= 50 Hz). */
  std::vector<VehicleState> referenceTrajectory(double rate_hz) const;
  /** (b) Number of complete sweeps and sweep k (LidarScan + undistorted truth). */
  size_t sweepCount() const { return lidar_.sweepCount(duration()); }
  SimulatedSweep sweep(size_t k) const { return lidar_.sweep(k, *route_, *caster_); }
  /** (c) Labelled time ranges (segments.csv). */
  std::vector<Segment> segments() const { return route_->segments(); }
  /** (d) The static world as surface points every spacing_m, within max_distance_m of the route. */
  std::vector<Eigen::Vector3f> staticWorldPoints(double spacing_m, double max_distance_m) const;

 private:
  void checkRouteClearance() const;

  Scenario scenario_;
  std::unique_ptr<World> world_;  // heap: the ray caster refers to it, moves keep it in place
  std::unique_ptr<Route> route_;
  std::unique_ptr<RayCaster> caster_;
  Vlp16Simulator lidar_;
};

}  // namespace ins_ndt_fdie::sim
