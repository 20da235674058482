/** @brief Internal: shared state of the procedural world builder (blocks, furniture, traffic). */
#pragma once

#include "world.h"

#include <random>

namespace ins_ndt_fdie::sim::detail {

/** Everything the build steps share: parameters, the world being built and one RNG. */
struct BuildContext {
  BuildContext(const Scenario& s, World& w);

  const Scenario& scenario;
  const WorldParams& params;
  World& world;
  std::mt19937_64 rng;  // one generator, drawn in a fixed order: same seed, same world
  std::vector<RouteLegGeometry> legs;

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  double streetX(int i) const { return params.grid_origin_m[0] + i * params.block_pitch_m; }
  double streetY(int j) const { return params.grid_origin_m[1] + j * params.block_pitch_m; }
  /** The route leg whose centre line passes within `tolerance_m` of p (nearest), or null. */
  const RouteLegGeometry* legNear(const Eigen::Vector2d& p, double tolerance_m) const;
  /** Distance from p to the nearest street centre line crossing a leg of direction `dir`. */
  double distanceToCrossStreet(const Eigen::Vector2d& p, const Eigen::Vector2d& dir) const;
  /** Road height at p plus dz. */
  Eigen::Vector3d onRoad(const Eigen::Vector2d& p, double dz) const;
};

void addBuildingBlocks(BuildContext& ctx);
void addStreetFurniture(BuildContext& ctx);
void addBridges(BuildContext& ctx);
void addTunnels(BuildContext& ctx);
void addCrossTraffic(BuildContext& ctx);

}  // namespace ins_ndt_fdie::sim::detail
