/** @brief Simulation assembly, route clearance check and the static-world point sampling. */
#include "simulation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ins_ndt_fdie::sim {
namespace {

/** A 2 m raster of "within max_distance_m of the route", for cropping exported points. */
struct RouteMask {
  double x0, y0, cell = 2.0;
  int nx, ny;
  std::vector<uint8_t> near;
  bool contains(double x, double y) const {
    const int ix = static_cast<int>((x - x0) / cell), iy = static_cast<int>((y - y0) / cell);
    return ix >= 0 && iy >= 0 && ix < nx && iy < ny && near[static_cast<size_t>(iy) * nx + ix];
  }
};

RouteMask makeRouteMask(const Route& route, double max_distance_m) {
  std::vector<Eigen::Vector2d> samples;
  for (double s = 0.0; s <= route.path().length(); s += 2.0)
    samples.push_back(route.path().at(s).xy_m);
  Eigen::Vector2d lo = samples[0], hi = samples[0];
  for (const auto& p : samples) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  RouteMask m;
  m.x0 = lo.x() - max_distance_m - m.cell;
  m.y0 = lo.y() - max_distance_m - m.cell;
  m.nx = static_cast<int>((hi.x() - lo.x() + 2 * max_distance_m) / m.cell) + 3;
  m.ny = static_cast<int>((hi.y() - lo.y() + 2 * max_distance_m) / m.cell) + 3;
  m.near.assign(static_cast<size_t>(m.nx) * m.ny, 0);
  const int r = static_cast<int>(std::ceil(max_distance_m / m.cell));
  for (const auto& p : samples) {
    const int cx = static_cast<int>((p.x() - m.x0) / m.cell);
    const int cy = static_cast<int>((p.y() - m.y0) / m.cell);
    for (int iy = std::max(0, cy - r); iy <= std::min(m.ny - 1, cy + r); ++iy)
      for (int ix = std::max(0, cx - r); ix <= std::min(m.nx - 1, cx + r); ++ix)
        if (std::hypot(ix - cx, iy - cy) * m.cell <= max_distance_m)
          m.near[static_cast<size_t>(iy) * m.nx + ix] = 1;
  }
  return m;
}

/** Surface samples of one primitive (no bottom faces), in ENU. */
void samplePrimitive(const Primitive& p, double spacing, std::vector<Eigen::Vector3d>& pts,
                     std::vector<Eigen::Vector3d>& normals) {
  if (p.kind == PrimitiveKind::kBox) {
    const Eigen::Vector3d h = p.half_extent_m;
    for (int axis = 0; axis < 3; ++axis) {
      for (int sign = -1; sign <= 1; sign += 2) {
        if (axis == 2 && sign < 0) continue;
        const int a = (axis + 1) % 3, b = (axis + 2) % 3;
        const int na = std::max(1, static_cast<int>(2 * h[a] / spacing));
        const int nb = std::max(1, static_cast<int>(2 * h[b] / spacing));
        for (int i = 0; i <= na; ++i) {
          for (int j = 0; j <= nb; ++j) {
            Eigen::Vector3d l;
            l[axis] = sign * h[axis];
            l[a] = -h[a] + 2 * h[a] * i / na;
            l[b] = -h[b] + 2 * h[b] * j / nb;
            Eigen::Vector3d n = Eigen::Vector3d::Zero();
            n[axis] = sign;
            auto rot = [&](const Eigen::Vector3d& v) {
              return Eigen::Vector3d(p.cos_yaw * v.x() - p.sin_yaw * v.y(),
                                     p.sin_yaw * v.x() + p.cos_yaw * v.y(), v.z());
            };
            pts.push_back(p.center_m + rot(l));
            normals.push_back(rot(n));
          }
        }
      }
    }
    return;
  }
  const double r = p.radius_m;
  const int n_around = std::max(6, static_cast<int>(2 * M_PI * r / spacing));
  if (p.kind == PrimitiveKind::kCylinder) {
    const double h = p.half_extent_m.z();
    for (double z = -h; z <= h; z += spacing)
      for (int k = 0; k < n_around; ++k) {
        const double az = 2 * M_PI * k / n_around;
        const Eigen::Vector3d n(std::cos(az), std::sin(az), 0);
        pts.push_back(p.center_m + Eigen::Vector3d(r * n.x(), r * n.y(), z));
        normals.push_back(n);
      }
    return;
  }
  const int n_rings = std::max(3, static_cast<int>(M_PI * r / spacing));
  for (int i = 0; i <= n_rings; ++i) {
    const double polar = M_PI * i / n_rings;
    const int n = std::max(1, static_cast<int>(n_around * std::sin(polar)));
    for (int k = 0; k < n; ++k) {
      const double az = 2 * M_PI * k / n;
      const Eigen::Vector3d d(std::sin(polar) * std::cos(az), std::sin(polar) * std::sin(az),
                              std::cos(polar));
      pts.push_back(p.center_m + r * d);
      normals.push_back(d);
    }
  }
}

}  // namespace

Simulation::Simulation(const Scenario& scenario)
    : scenario_(scenario),
      world_(std::make_unique<World>(buildWorld(scenario))),
      route_(std::make_unique<Route>(scenario, world_->ground)),
      lidar_(scenario.lidar, static_cast<uint64_t>(scenario.header.seed)) {
  for (double s = 0.0; s <= route_->path().length(); s += 5.0)
    world_->include(route_->path().at(s).xy_m);
  caster_ = std::make_unique<RayCaster>(*world_);
  checkRouteClearance();
}

Simulation Simulation::fromFile(const std::string& scenario_path) {
  return Simulation(loadScenario(scenario_path));
}

std::vector<VehicleState> Simulation::referenceTrajectory(double rate_hz) const {
  return sampleTrajectory(*route_, rate_hz);
}

void Simulation::checkRouteClearance() const {
  // The vehicle's body: 1.8 m wide, up to 2 m above the road, sampled every 0.5 m.
  const RoutePath& path = route_->path();
  for (double s = 0.0; s <= path.length(); s += 0.5) {
    const PathPoint p = path.at(s);
    const Eigen::Vector2d left(-std::sin(p.heading_rad), std::cos(p.heading_rad));
    for (double lateral : {-0.9, 0.0, 0.9}) {
      for (double height : {0.3, 1.2, 2.0}) {
        const Eigen::Vector2d xy = p.xy_m + lateral * left;
        const Eigen::Vector3d q(xy.x(), xy.y(), world_->ground.roadHeight(xy.x(), xy.y()) + height);
        size_t count = 0;
        const uint32_t* items = caster_->cellItems(xy, count);
        for (size_t k = 0; k < count; ++k) {
          if (!world_->primitives[items[k]].contains(q)) continue;
          std::ostringstream msg;
          msg.precision(1);
          msg << std::fixed << scenario_.source << ": route.legs[" << path.legAt(s)
              << "]: the route passes through '" << world_->labels[items[k]] << "' at s = " << s
              << " m, (x, y) = (" << xy.x() << ", " << xy.y() << ") m";
          throw ConfigError(msg.str());
        }
      }
    }
  }
}

std::vector<Eigen::Vector3f> Simulation::staticWorldPoints(double spacing_m,
                                                           double max_distance_m) const {
  const RouteMask mask = makeRouteMask(*route_, max_distance_m);
  std::vector<Eigen::Vector3f> out;
  const GroundModel& g = world_->ground;
  for (int iy = 0; iy < mask.ny; ++iy)
    for (int ix = 0; ix < mask.nx; ++ix) {
      if (!mask.near[static_cast<size_t>(iy) * mask.nx + ix]) continue;
      const double x0 = mask.x0 + ix * mask.cell, y0 = mask.y0 + iy * mask.cell;
      for (double y = y0; y < y0 + mask.cell - 1e-9; y += spacing_m)
        for (double x = x0; x < x0 + mask.cell - 1e-9; x += spacing_m) {
          const Eigen::Vector3d p(x, y, g.terrainHeight(x, y));
          const bool under_a_solid = caster_->insideSolid(p + Eigen::Vector3d(0, 0, 0.05));
          if (!under_a_solid) out.push_back(p.cast<float>());
        }
    }
  std::vector<Eigen::Vector3d> pts, normals;
  for (const Primitive& prim : world_->primitives) {
    if (!mask.contains(prim.center_m.x(), prim.center_m.y())) continue;
    pts.clear();
    normals.clear();
    samplePrimitive(prim, spacing_m, pts, normals);
    for (size_t k = 0; k < pts.size(); ++k) {
      const Eigen::Vector3d& p = pts[k];
      if (p.z() < g.terrainHeight(p.x(), p.y()) - 0.02) continue;  // buried foundations
      if (caster_->insideSolid(p + 0.05 * normals[k])) continue;   // hidden by a neighbour
      out.push_back(p.cast<float>());
    }
  }
  return out;
}

}  // namespace ins_ndt_fdie::sim
