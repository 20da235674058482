/** @brief World container, route leg geometry and the motion of moving objects. */
#include "world.h"

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie::sim {

double RouteLegGeometry::distanceTo(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d d = to_m - from_m;
  const double len2 = d.squaredNorm();
  const double u = len2 > 0 ? std::clamp((p - from_m).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (from_m + u * d - p).norm();
}

std::vector<RouteLegGeometry> routeLegs(const RouteParams& route) {
  std::vector<RouteLegGeometry> legs;
  Eigen::Vector2d from(route.start_m[0], route.start_m[1]);
  for (const auto& leg : route.legs) {
    const Eigen::Vector2d to(leg.to_m[0], leg.to_m[1]);
    legs.push_back({from, to, leg.type});
    from = to;
  }
  return legs;
}

Primitive MovingObject::at(double t, const GroundModel& ground) const {
  const double travelled = phase_m + speed_mps * t;
  const double period = ping_pong ? 2.0 * lane_length_m : lane_length_m;
  double along = std::fmod(travelled, period);
  if (along < 0) along += period;
  Eigen::Vector2d heading = lane_direction;
  if (ping_pong && along > lane_length_m) {
    along = period - along;  // walking back
    heading = -heading;
  }
  const Eigen::Vector2d xy = lane_start_m + along * lane_direction;
  Primitive p = shape;
  p.center_m =
      Eigen::Vector3d(xy.x(), xy.y(), ground.roadHeight(xy.x(), xy.y()) + shape.half_extent_m.z());
  p.cos_yaw = heading.x();
  p.sin_yaw = heading.y();
  return p;
}

int32_t World::add(const Primitive& p, std::string label) {
  primitives.push_back(p);
  labels.push_back(std::move(label));
  include(p.boundsMin().head<2>());
  include(p.boundsMax().head<2>());
  return static_cast<int32_t>(primitives.size() - 1);
}

void World::include(const Eigen::Vector2d& p) {
  if (!has_bounds) {
    bounds_min_m = bounds_max_m = p;
    has_bounds = true;
  }
  bounds_min_m = bounds_min_m.cwiseMin(p);
  bounds_max_m = bounds_max_m.cwiseMax(p);
}

std::vector<Primitive> World::movingAt(double t) const {
  std::vector<Primitive> boxes;
  boxes.reserve(moving_objects.size());
  for (const auto& m : moving_objects) boxes.push_back(m.at(t, ground));
  return boxes;
}

}  // namespace ins_ndt_fdie::sim
