/** @brief The simulated world: static primitives, analytic terrain and moving objects. */
#pragma once

#include "ground.h"
#include "primitives.h"
#include "scenario.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace ins_ndt_fdie::sim {

/**
 * A box that moves along a straight line at constant speed, e.g. cross traffic at an
 * intersection. `ping_pong` objects walk back and forth (pedestrians); others wrap around
 * (a car leaves at one end of its lane and a new one enters at the other).
 */
struct MovingObject {
  Primitive shape;  ///< size, reflectivity, category; centre ignored
  Eigen::Vector2d lane_start_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d lane_direction = Eigen::Vector2d::UnitX();  ///< unit
  double lane_length_m = 100.0;
  double speed_mps = 10.0;
  double phase_m = 0.0;  ///< distance already travelled at t = 0
  bool ping_pong = false;
  std::string label;

  /** The object's box at time t, standing on the road. */
  Primitive at(double t, const GroundModel& ground) const;
};

/** A straight leg of the route as the world builder sees it (vertices in ENU). */
struct RouteLegGeometry {
  Eigen::Vector2d from_m, to_m;
  std::string type;
  Eigen::Vector2d direction() const { return (to_m - from_m).normalized(); }
  double length() const { return (to_m - from_m).norm(); }
  double distanceTo(const Eigen::Vector2d& p) const;
};

/** Route legs from the scenario's route section (start_m, then each leg's to_m). */
std::vector<RouteLegGeometry> routeLegs(const RouteParams& route);

struct World {
  GroundModel ground;
  std::vector<Primitive> primitives;
  std::vector<std::string> labels;  ///< one per primitive, names it in messages
  std::vector<MovingObject> moving_objects;
  Eigen::Vector2d bounds_min_m = Eigen::Vector2d::Zero();  ///< xy extent of primitives and route
  Eigen::Vector2d bounds_max_m = Eigen::Vector2d::Zero();
  bool has_bounds = false;

  int32_t add(const Primitive& p, std::string label);
  /** Grows the xy bounds to include p. */
  void include(const Eigen::Vector2d& p);
  /** Moving objects' boxes at time t. */
  std::vector<Primitive> movingAt(double t) const;
};

/**
 * Builds the procedural world of a scenario: blocks of buildings styled by the route leg
 * they face, street furniture, bridges over the ravine, tunnels, cross traffic. Deterministic
 * for a given scenario (std::mt19937_64 seeded with header.seed). Throws ConfigError on
 * inconsistent layouts (e.g. a ravine on a slope).
 */
World buildWorld(const Scenario& scenario);

}  // namespace ins_ndt_fdie::sim
