/** @brief Ray casting through a uniform 2D grid over the world's primitives and its terrain. */
#pragma once

#include "world.h"

#include <cstdint>
#include <vector>

namespace ins_ndt_fdie::sim {

/**
 * Nearest-hit ray casting. The static primitives are binned by their xy footprint into a
 * uniform grid (cities are 2.5D, so columns beat a 3D grid in memory at the same speed);
 * each column keeps the z range of its contents and an upper bound of the terrain, so a
 * ray crossing a column above everything costs a few comparisons. Rays are walked column by
 * column (Amanatides-Woo); a per-primitive mailbox avoids testing a large building once per
 * column. Terrain hits are exact roots of z_ray(t) - z_terrain(x(t), y(t)).
 *
 * cast() is const but uses a mutable mailbox: use one RayCaster per thread.
 */
class RayCaster {
 public:
  struct Options {
    double cell_size_m = 4.0;
    double margin_m = 120.0;  ///< grid extends beyond the world so sensors stay inside
  };

  RayCaster(const World& world, Options options);
  explicit RayCaster(const World& world) : RayCaster(world, Options{}) {}

  /** Nearest hit of the static world (primitives and terrain) within (0, max_range_m]. */
  Hit cast(const Ray& ray, double max_range_m) const;
  /** As cast(), also against `dynamic` boxes (ids offset by kDynamicIdOffset + index). */
  Hit cast(const Ray& ray, double max_range_m, const std::vector<Primitive>& dynamic) const;
  /** Reference implementation: every primitive, terrain by fine marching. For tests. */
  Hit castBruteForce(const Ray& ray, double max_range_m) const;
  /** True when p lies inside a static primitive. */
  bool insideSolid(const Eigen::Vector3d& p) const;
  /** Ids of static primitives whose footprint column contains p. */
  const uint32_t* cellItems(const Eigen::Vector2d& p, size_t& count) const;

  static constexpr int32_t kDynamicIdOffset = 1 << 28;
  const World& world() const { return world_; }
  size_t cellCount() const { return cell_zmax_.size(); }
  size_t rayCount() const { return ray_count_; }

 private:
  bool cellOf(double x, double y, int& ix, int& iy) const;
  void buildGrid();
  double groundGap(const Ray& ray, double t) const;
  double groundRoot(const Ray& ray, double t_above, double f_above, double t_below,
                    double f_below) const;
  bool groundInSpan(const Ray& ray, double t0, double t1, Hit& hit) const;
  void testCell(size_t cell, const Ray& ray, Hit& hit) const;
  void setGroundHit(const Ray& ray, double t, Hit& hit) const;

  const World& world_;
  Options options_;
  double x0_ = 0, y0_ = 0, inv_cell_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<uint32_t> cell_start_, cell_items_;
  std::vector<float> cell_zmin_, cell_zmax_, cell_ground_max_;
  double world_zmax_ = 0.0;
  mutable std::vector<uint32_t> mailbox_;
  mutable uint32_t stamp_ = 0;
  mutable size_t ray_count_ = 0;
};

}  // namespace ins_ndt_fdie::sim
