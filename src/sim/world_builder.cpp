/** @brief Procedural blocks of buildings whose style follows the route leg they face. */
#include "world_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ins_ndt_fdie::sim {
namespace detail {
namespace {

constexpr double kOpenFieldHalfWidth_m = 70.0;  // no building this close to a feature-poor road

/** One side of a block's building line: lots are laid along `along`, facing `outward`. */
struct BlockSide {
  Eigen::Vector2d corner;   // start of the side on the building line
  Eigen::Vector2d along;    // unit, along the street
  Eigen::Vector2d outward;  // unit, towards the street
  double length_m;
  double max_depth_m;  // half the block, so opposite lots meet in the middle
  std::string block_name;
};

struct LotStyle {
  double frontage_min_m, frontage_max_m, height_min_m, height_max_m;
  double setback_max_m, depth_min_m, depth_max_m, gap_probability, yaw_jitter_rad;
  float reflectivity;
};

LotStyle styleFor(const std::string& type, const WorldParams& w) {
  if (type == "canyon")
    return {15, 30, w.canyon_height_min_m, w.canyon_height_max_m, 0.5, 15, 30, 0.0, 0.0, 0.45f};
  if (type == "open_sky")
    return {10, 20, w.low_height_min_m, w.low_height_max_m, 10.0, 8, 14, 0.4, 0.17, 0.55f};
  // intersection_dynamic, tunnel and streets off the route: ordinary mid-rise city.
  return {12, 25, w.city_height_min_m, w.city_height_max_m, 2.0, 12, 25, 0.1, 0.0, 0.5f};
}

/** Pilasters along the facade and a ground-floor canopy: the relief NDT cells feed on. */
void addFacadeRelief(BuildContext& ctx, const Eigen::Vector2d& front_mid, const BlockSide& side,
                     double frontage_m, double base_z, double height_m, const std::string& name) {
  const double yaw = std::atan2(side.along.y(), side.along.x());
  const double spacing_m = ctx.uniform(4.0, 7.0);
  for (double u = -0.5 * frontage_m + 0.5; u < 0.5 * frontage_m; u += spacing_m) {
    const Eigen::Vector2d xy = front_mid + u * side.along + 0.2 * side.outward;
    ctx.world.add(makeBox(Eigen::Vector3d(xy.x(), xy.y(), base_z + 0.5 * height_m),
                          Eigen::Vector3d(0.5, 0.4, height_m), yaw, 0.5f, Category::kFacadeRelief),
                  name + " pilaster");
  }
  if (ctx.chance(0.6)) {
    const Eigen::Vector2d xy = front_mid + 0.6 * side.outward;
    const double ground_z = ctx.world.ground.roadHeight(xy.x(), xy.y());
    ctx.world.add(
        makeBox(Eigen::Vector3d(xy.x(), xy.y(), ground_z + 3.8),
                Eigen::Vector3d(frontage_m - 1.0, 1.2, 0.4), yaw, 0.6f, Category::kFacadeRelief),
        name + " canopy");
  }
}

bool overlapsRavine(const BuildContext& ctx, double x0, double x1) {
  const auto& g = ctx.world.ground;
  if (!g.hasRavine()) return false;
  return x1 > g.ravineCenterX() - g.ravineHalfSpan() && x0 < g.ravineCenterX() + g.ravineHalfSpan();
}

void addLot(BuildContext& ctx, const BlockSide& side, double u0, double frontage_m, int lot) {
  const WorldParams& w = ctx.params;
  const Eigen::Vector2d front_mid = side.corner + (u0 + 0.5 * frontage_m) * side.along;
  const Eigen::Vector2d street_point =
      front_mid + (w.sidewalk_m + 0.5 * w.street_width_m) * side.outward;
  const RouteLegGeometry* leg = ctx.legNear(street_point, 0.5 * w.street_width_m);
  const std::string type = leg ? leg->type : "city";
  const LotStyle style = styleFor(type, w);
  // Draw every random number before deciding to skip, so one lot's style never shifts the
  // random stream of the lots after it.
  const double setback = ctx.uniform(0.0, style.setback_max_m);
  const double depth =
      std::min(ctx.uniform(style.depth_min_m, style.depth_max_m), side.max_depth_m - setback);
  const double height = ctx.uniform(style.height_min_m, style.height_max_m);
  const double yaw_jitter = ctx.uniform(-style.yaw_jitter_rad, style.yaw_jitter_rad);
  const bool gap = ctx.chance(style.gap_probability);
  const float reflectivity = style.reflectivity + static_cast<float>(ctx.uniform(-0.1, 0.1));
  if (type == "feature_poor" || gap || depth < 4.0) return;  // open fields stay empty
  const Eigen::Vector2d c = front_mid - (setback + 0.5 * depth) * side.outward;
  for (const auto& other : ctx.legs)  // fields extend across corners, whatever the lot faces
    if (other.type == "feature_poor" && other.distanceTo(c) < kOpenFieldHalfWidth_m) return;
  const double yaw = std::atan2(side.along.y(), side.along.x()) + yaw_jitter;
  const Primitive footprint =
      makeBox(Eigen::Vector3d(c.x(), c.y(), 0.0), Eigen::Vector3d(frontage_m - 0.6, depth, 1.0),
              yaw, 0.f, Category::kBuilding);
  const Eigen::Vector3d lo = footprint.boundsMin(), hi = footprint.boundsMax();
  if (overlapsRavine(ctx, lo.x(), hi.x())) return;
  const Eigen::Vector2d bounds = ctx.world.ground.terrainBounds(lo.x(), hi.x(), lo.y(), hi.y());
  const double base_z = bounds[0] - 1.0;  // buried a little so no gap shows on slopes
  const double top_z = ctx.world.ground.roadHeight(c.x(), c.y()) + height;
  const std::string name = side.block_name + " lot " + std::to_string(lot) + " (" + type + ")";
  ctx.world.add(makeBox(Eigen::Vector3d(c.x(), c.y(), 0.5 * (base_z + top_z)),
                        Eigen::Vector3d(frontage_m - 0.6, depth, top_z - base_z), yaw, reflectivity,
                        Category::kBuilding),
                "building " + name);
  if (height >= 12.0 && setback < 1.0)
    addFacadeRelief(ctx, front_mid - setback * side.outward, side, frontage_m - 0.6, base_z,
                    top_z - base_z, name);
}

void addSide(BuildContext& ctx, const BlockSide& side) {
  double u = 0.0;
  int lot = 0;
  while (u < side.length_m - 6.0) {
    const auto* leg =
        ctx.legNear(side.corner + (u + 5.0) * side.along +
                        (ctx.params.sidewalk_m + 0.5 * ctx.params.street_width_m) * side.outward,
                    0.5 * ctx.params.street_width_m);
    const LotStyle style = styleFor(leg ? leg->type : "city", ctx.params);
    double frontage = ctx.uniform(style.frontage_min_m, style.frontage_max_m);
    if (side.length_m - (u + frontage) < 6.0) frontage = side.length_m - u;  // no slivers
    addLot(ctx, side, u, frontage, lot++);
    u += frontage;
  }
}

}  // namespace

void addBuildingBlocks(BuildContext& ctx) {
  const WorldParams& w = ctx.params;
  const double inset = 0.5 * w.street_width_m + w.sidewalk_m;
  for (int i = 0; i + 1 < w.streets_x; ++i) {
    for (int j = 0; j + 1 < w.streets_y; ++j) {
      const double x0 = ctx.streetX(i) + inset, x1 = ctx.streetX(i + 1) - inset;
      const double y0 = ctx.streetY(j) + inset, y1 = ctx.streetY(j + 1) - inset;
      const std::string name = "block (" + std::to_string(i) + "," + std::to_string(j) + ")";
      const double half_x = 0.5 * (x1 - x0), half_y = 0.5 * (y1 - y0);
      const BlockSide sides[4] = {{{x0, y0}, {1, 0}, {0, -1}, x1 - x0, half_y, name + " south"},
                                  {{x1, y1}, {-1, 0}, {0, 1}, x1 - x0, half_y, name + " north"},
                                  {{x0, y1}, {0, -1}, {-1, 0}, y1 - y0, half_x, name + " west"},
                                  {{x1, y0}, {0, 1}, {1, 0}, y1 - y0, half_x, name + " east"}};
      for (const auto& side : sides) addSide(ctx, side);
    }
  }
}

}  // namespace detail

World buildWorld(const Scenario& scenario) {
  World world;
  world.ground = GroundModel(scenario.world);
  detail::BuildContext ctx(scenario, world);
  for (const auto& leg : ctx.legs) {
    world.include(leg.from_m);
    world.include(leg.to_m);
  }
  if (scenario.world.procedural_blocks) {
    detail::addBuildingBlocks(ctx);
    detail::addStreetFurniture(ctx);
    detail::addCrossTraffic(ctx);
  }
  detail::addBridges(ctx);
  detail::addTunnels(ctx);
  const auto& boxes = scenario.world.extra_boxes;
  for (size_t i = 0; i < boxes.size(); ++i) {
    const auto& b = boxes[i];
    world.add(
        makeBox(Eigen::Vector3d(b.center_m[0], b.center_m[1], b.center_m[2]),
                Eigen::Vector3d(b.size_m[0], b.size_m[1], b.size_m[2]), b.yaw_deg * M_PI / 180.0,
                static_cast<float>(b.reflectivity), Category::kWall),
        "world.extra_boxes[" + std::to_string(i) + "]");
  }
  return world;
}

}  // namespace ins_ndt_fdie::sim
