/** @brief Street furniture along the route, bridges over the ravine, tunnels and cross traffic. */
#include "world_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace ins_ndt_fdie::sim::detail {
namespace {

Eigen::Vector2d leftOf(const Eigen::Vector2d& d) { return {-d.y(), d.x()}; }
double yawOf(const Eigen::Vector2d& d) { return std::atan2(d.y(), d.x()); }

void addPole(BuildContext& ctx, const Eigen::Vector2d& xy, const Eigen::Vector2d& to_road,
             const std::string& name) {
  const double height = ctx.uniform(6.0, 8.0);
  ctx.world.add(makeCylinder(ctx.onRoad(xy, 0.0), 0.12, height, 0.4f, Category::kPole),
                name + " pole");
  // The luminaire arm reaching over the road: a small, high, distinctive feature.
  const Eigen::Vector2d arm = xy + 0.8 * to_road;
  ctx.world.add(makeBox(ctx.onRoad(arm, height - 0.1), Eigen::Vector3d(1.6, 0.3, 0.2),
                        yawOf(to_road), 0.7f, Category::kPole),
                name + " luminaire");
}

void addTree(BuildContext& ctx, const Eigen::Vector2d& xy, const std::string& name) {
  const double trunk_h = ctx.uniform(2.0, 3.5), trunk_r = ctx.uniform(0.15, 0.3);
  const double crown_r = ctx.uniform(1.5, 3.0);
  ctx.world.add(makeCylinder(ctx.onRoad(xy, -0.5), trunk_r, trunk_h + 0.5, 0.35f, Category::kTrunk),
                name + " tree trunk");
  ctx.world.add(
      makeSphere(ctx.onRoad(xy, trunk_h + 0.7 * crown_r), crown_r, 0.3f, Category::kCrown),
      name + " tree crown");
}

void addParkedCar(BuildContext& ctx, const Eigen::Vector2d& xy, const Eigen::Vector2d& dir,
                  const std::string& name) {
  const double yaw = yawOf(dir) + ctx.uniform(-0.05, 0.05);
  ctx.world.add(makeBox(ctx.onRoad(xy, 0.75), Eigen::Vector3d(4.5, 1.8, 1.5), yaw,
                        static_cast<float>(ctx.uniform(0.3, 0.9)), Category::kParkedCar),
                name + " parked car");
}

void addLowWall(BuildContext& ctx, const Eigen::Vector2d& xy, const Eigen::Vector2d& dir,
                const std::string& name) {
  const double length = ctx.uniform(8.0, 20.0), height = ctx.uniform(1.2, 2.0);
  ctx.world.add(
      makeBox(ctx.onRoad(xy, 0.5 * height - 0.5), Eigen::Vector3d(length, 0.3, height + 1.0),
              yawOf(dir), 0.5f, Category::kWall),
      name + " wall");
}

/** Furniture on one side (+1 left, -1 right) of one leg, styled by the leg type. */
void furnishLegSide(BuildContext& ctx, const RouteLegGeometry& leg, int leg_index, int side) {
  const WorldParams& w = ctx.params;
  const Eigen::Vector2d dir = leg.direction(), out = side * leftOf(dir);
  const std::string name = "route.legs[" + std::to_string(leg_index) + "]";
  const std::string& type = leg.type;
  if (type == "tunnel") return;
  const bool open = type == "open_sky", poor = type == "feature_poor";
  const double pole_spacing = poor ? 60.0 : (open ? 30.0 : 25.0);
  const double tree_probability = open ? 0.7 : (type == "canyon" ? 0.2 : 0.5);
  const double car_probability = (type == "canyon" || type == "intersection_dynamic") ? 0.5 : 0.0;
  const double kerb = 0.5 * w.street_width_m;
  for (double s = 3.0; s < leg.length() - 3.0; s += 1.0) {
    const Eigen::Vector2d on_line = leg.from_m + s * dir;
    const double cross = ctx.distanceToCrossStreet(on_line, dir);
    const int step = static_cast<int>(s);
    if (cross < kerb + 3.0) continue;
    if (step % static_cast<int>(pole_spacing) == 0 && (!poor || side > 0))
      addPole(ctx, on_line + (kerb + 0.6) * out, -out, name);
    if (!poor && step % 12 == 6 && ctx.chance(tree_probability))
      addTree(ctx, on_line + (kerb + std::max(1.0, 0.5 * w.sidewalk_m)) * out, name);
    if (car_probability > 0 && step % 7 == 3 && cross > kerb + 8.0 && ctx.chance(car_probability))
      addParkedCar(ctx, on_line + (kerb - 1.2) * out, dir, name);
    if (open && step % 25 == 12 && ctx.chance(0.5))
      addLowWall(ctx, on_line + (kerb + w.sidewalk_m + 0.2) * out, dir, name);
  }
}

}  // namespace

BuildContext::BuildContext(const Scenario& s, World& w)
    : scenario(s),
      params(s.world),
      world(w),
      rng(static_cast<uint64_t>(s.header.seed)),
      legs(routeLegs(s.route)) {}

const RouteLegGeometry* BuildContext::legNear(const Eigen::Vector2d& p, double tolerance_m) const {
  const RouteLegGeometry* best = nullptr;
  double best_d = tolerance_m;
  for (const auto& leg : legs) {
    const double d = leg.distanceTo(p);
    if (d <= best_d) {
      best_d = d;
      best = &leg;
    }
  }
  return best;
}

double BuildContext::distanceToCrossStreet(const Eigen::Vector2d& p,
                                           const Eigen::Vector2d& dir) const {
  double best = std::numeric_limits<double>::infinity();
  const bool along_x = std::abs(dir.x()) >= std::abs(dir.y());
  const int n = along_x ? params.streets_x : params.streets_y;
  for (int i = 0; i < n; ++i)
    best = std::min(best, along_x ? std::abs(p.x() - streetX(i)) : std::abs(p.y() - streetY(i)));
  return best;
}

Eigen::Vector3d BuildContext::onRoad(const Eigen::Vector2d& p, double dz) const {
  return {p.x(), p.y(), world.ground.roadHeight(p.x(), p.y()) + dz};
}

void addStreetFurniture(BuildContext& ctx) {
  for (size_t i = 0; i < ctx.legs.size(); ++i) {
    furnishLegSide(ctx, ctx.legs[i], static_cast<int>(i), +1);
    furnishLegSide(ctx, ctx.legs[i], static_cast<int>(i), -1);
  }
}

void addBridges(BuildContext& ctx) {
  const GroundModel& g = ctx.world.ground;
  if (!g.hasRavine()) return;
  const WorldParams& w = ctx.params;
  const double xc = g.ravineCenterX(), span = g.ravineHalfSpan() + 2.0;
  for (int i = 0; i < w.streets_x; ++i) {
    if (std::abs(ctx.streetX(i) - xc) < span + 0.5 * w.street_width_m)
      throw ConfigError(ctx.scenario.source +
                        ": world: key 'trench_x_m': the ravine at x = " + std::to_string(xc) +
                        " m cuts the north-south street at x = " + std::to_string(ctx.streetX(i)) +
                        " m");
  }
  for (int j = 0; j < w.streets_y; ++j) {
    const double y = ctx.streetY(j), top = g.roadHeight(xc, y);
    for (double x = xc - span; x <= xc + span; x += 0.5) {
      if (std::abs(g.roadHeight(x, y) - top) > 0.02)
        throw ConfigError(ctx.scenario.source + ": world: key 'trench_x_m': the bridge at (" +
                          std::to_string(xc) + ", " + std::to_string(y) +
                          ") m is on a ground ramp; bridges need a flat road");
    }
    const std::string name = "bridge at y = " + std::to_string(y);
    const double width = w.street_width_m + 2.0 * w.sidewalk_m;
    ctx.world.add(makeBox(Eigen::Vector3d(xc, y, top - 0.6), Eigen::Vector3d(2 * span, width, 1.2),
                          0.0, 0.2f, Category::kBridge),
                  name + " deck");
    for (int side = -1; side <= 1; side += 2)
      ctx.world.add(makeBox(Eigen::Vector3d(xc, y + side * (0.5 * width - 0.15), top + 0.55),
                            Eigen::Vector3d(2 * span, 0.3, 1.1), 0.0, 0.6f, Category::kBridge),
                    name + " parapet");
    const double floor = g.terrainHeight(xc, y);
    ctx.world.add(makeCylinder(Eigen::Vector3d(xc, y, floor - 0.5), 0.8, top - 1.2 - floor + 0.5,
                               0.4f, Category::kBridge),
                  name + " pier");
  }
}

void addTunnels(BuildContext& ctx) {
  const WorldParams& w = ctx.params;
  const double clearance = w.tunnel_clearance_m, kerb = 0.5 * w.street_width_m;
  for (size_t i = 0; i < ctx.legs.size(); ++i) {
    const auto& leg = ctx.legs[i];
    if (leg.type != "tunnel") continue;
    const Eigen::Vector2d dir = leg.direction();
    const std::string name = "tunnel of route.legs[" + std::to_string(i) + "]";
    // Stop short of intersections so cross streets stay open.
    const double margin = kerb + 2.0;
    const double s0 = ctx.distanceToCrossStreet(leg.from_m, dir) < 1.0 ? margin : 0.0;
    const double s1 =
        leg.length() - (ctx.distanceToCrossStreet(leg.to_m, dir) < 1.0 ? margin : 0.0);
    for (double s = s0; s < s1 - 1e-6; s += 5.0) {
      const double piece = std::min(5.0, s1 - s);
      const Eigen::Vector2d mid = leg.from_m + (s + 0.5 * piece) * dir;
      const double road = ctx.world.ground.roadHeight(mid.x(), mid.y());
      ctx.world.add(makeBox(Eigen::Vector3d(mid.x(), mid.y(), road + clearance + 0.5),
                            Eigen::Vector3d(piece, w.street_width_m + 1.0, 1.0), yawOf(dir), 0.3f,
                            Category::kTunnel),
                    name + " ceiling");
      for (int side = -1; side <= 1; side += 2) {
        const Eigen::Vector2d xy = mid + side * (kerb + 0.25) * leftOf(dir);
        ctx.world.add(makeBox(Eigen::Vector3d(xy.x(), xy.y(), road + 0.5 * clearance),
                              Eigen::Vector3d(piece, 0.5, clearance + 2.0), yawOf(dir), 0.45f,
                              Category::kTunnel),
                      name + " wall");
      }
    }
  }
}

void addCrossTraffic(BuildContext& ctx) {
  const WorldParams& w = ctx.params;
  std::set<std::pair<int, int>> done;
  for (const auto& leg : ctx.legs) {
    if (leg.type != "intersection_dynamic") continue;
    const Eigen::Vector2d d = leg.direction(), c = leftOf(d);
    for (int i = 0; i < w.streets_x; ++i) {
      for (int j = 0; j < w.streets_y; ++j) {
        const Eigen::Vector2d node(ctx.streetX(i), ctx.streetY(j));
        if (leg.distanceTo(node) > 1.0 || !done.insert({i, j}).second) continue;
        const std::string name =
            "intersection (" + std::to_string(i) + "," + std::to_string(j) + ")";
        for (int k = 0; k < w.vehicles_per_intersection; ++k) {
          MovingObject car;
          car.shape = makeBox(Eigen::Vector3d::Zero(), Eigen::Vector3d(4.5, 1.8, 1.5), 0.0,
                              static_cast<float>(ctx.uniform(0.3, 0.9)), Category::kMovingVehicle);
          car.lane_direction = (k % 2 == 0) ? c : Eigen::Vector2d(-c);
          car.lane_length_m = 160.0;
          const double lane_offset = (k % 2 == 0 ? 1.0 : -1.0) * 0.25 * w.street_width_m;
          const Eigen::Vector2d lane_mid = node + lane_offset * d;
          car.lane_start_m = lane_mid - 0.5 * car.lane_length_m * car.lane_direction;
          car.speed_mps = w.cross_traffic_speed_mps * ctx.uniform(0.7, 1.1);
          car.phase_m = ctx.uniform(0.0, car.lane_length_m);
          car.label = name + " vehicle " + std::to_string(k);
          ctx.world.moving_objects.push_back(car);
        }
        for (int k = 0; k < w.pedestrians_per_intersection; ++k) {
          MovingObject walker;
          walker.shape = makeBox(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.5, 0.5, 1.75), 0.0,
                                 0.35f, Category::kPedestrian);
          walker.ping_pong = true;
          walker.lane_direction = c;
          walker.lane_length_m = w.street_width_m + 2.0 * w.sidewalk_m;
          const double before = (k % 2 == 0 ? -1.0 : 1.0) * (0.5 * w.street_width_m + 1.5);
          walker.lane_start_m = node + before * d - 0.5 * walker.lane_length_m * c;
          walker.speed_mps = w.pedestrian_speed_mps * ctx.uniform(0.8, 1.2);
          walker.phase_m = ctx.uniform(0.0, 2.0 * walker.lane_length_m);
          walker.label = name + " pedestrian " + std::to_string(k);
          ctx.world.moving_objects.push_back(walker);
        }
      }
    }
  }
}

}  // namespace ins_ndt_fdie::sim::detail
