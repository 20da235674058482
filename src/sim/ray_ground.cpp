/** @brief Exact ray-terrain intersection: a bracketed root of z_ray(t) - z_terrain(t). */
#include "ray_caster.h"

#include <cmath>

namespace ins_ndt_fdie::sim {
namespace {
constexpr float kTerrainReflectivity = 0.18f;  // asphalt and dry soil look alike to 905 nm
constexpr double kRootTolerance_m = 1e-6;
}  // namespace

double RayCaster::groundGap(const Ray& ray, double t) const {
  const Eigen::Vector3d p = ray.origin + t * ray.direction;
  return p.z() - world_.ground.terrainHeight(p.x(), p.y());
}

double RayCaster::groundRoot(const Ray& ray, double t_above, double f_above, double t_below,
                             double f_below) const {
  // Illinois variant of regula falsi: bracketing (never escapes the span) and superlinear.
  int side = 0;
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double t = (t_above * f_below - t_below * f_above) / (f_below - f_above);
    const double f = groundGap(ray, t);
    if (std::abs(f) < kRootTolerance_m || t_below - t_above < kRootTolerance_m) return t;
    if (f > 0) {
      t_above = t;
      f_above = f;
      if (side == +1) f_below *= 0.5;
      side = +1;
    } else {
      t_below = t;
      f_below = f;
      if (side == -1) f_above *= 0.5;
      side = -1;
    }
  }
  return 0.5 * (t_above + t_below);
}

void RayCaster::setGroundHit(const Ray& ray, double t, Hit& hit) const {
  const Eigen::Vector3d p = ray.origin + t * ray.direction;
  hit.t = t;
  hit.normal = world_.ground.terrainNormal(p.x(), p.y());
  hit.primitive_id = Hit::kGround;
  hit.reflectivity = kTerrainReflectivity;
}

bool RayCaster::groundInSpan(const Ray& ray, double t0, double t1, Hit& hit) const {
  if (t1 <= t0) return false;
  const double f1 = groundGap(ray, t1);
  if (f1 > 0) return false;  // still above the terrain at the end of the span
  const double f0 = groundGap(ray, t0);
  if (f0 <= 0) return false;  // started below the terrain: not a visible surface
  setGroundHit(ray, groundRoot(ray, t0, f0, t1, f1), hit);
  return true;
}

}  // namespace ins_ndt_fdie::sim
