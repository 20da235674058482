/** @brief Grid construction and the column walk of the ray caster. */
#include "ray_caster.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ins_ndt_fdie::sim {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTmin = 1e-6;  // [m] hits closer than this are the ray's own surface
}  // namespace

RayCaster::RayCaster(const World& world, Options options) : world_(world), options_(options) {
  buildGrid();
  mailbox_.assign(world_.primitives.size(), 0);
}

void RayCaster::buildGrid() {
  const double cs = options_.cell_size_m;
  inv_cell_ = 1.0 / cs;
  x0_ = world_.bounds_min_m.x() - options_.margin_m;
  y0_ = world_.bounds_min_m.y() - options_.margin_m;
  nx_ = static_cast<int>(std::ceil((world_.bounds_max_m.x() + options_.margin_m - x0_) / cs)) + 1;
  ny_ = static_cast<int>(std::ceil((world_.bounds_max_m.y() + options_.margin_m - y0_) / cs)) + 1;
  const size_t n = static_cast<size_t>(nx_) * ny_;
  cell_zmin_.assign(n, std::numeric_limits<float>::infinity());
  cell_zmax_.assign(n, -std::numeric_limits<float>::infinity());
  std::vector<uint32_t> counts(n + 1, 0);
  world_zmax_ = -kInf;
  // Two passes (count, fill) give a compact CSR layout: one allocation, cache friendly.
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<uint32_t> fill;
    if (pass == 1) {
      cell_start_.assign(n + 1, 0);
      for (size_t c = 0; c < n; ++c) cell_start_[c + 1] = cell_start_[c] + counts[c];
      cell_items_.assign(cell_start_[n], 0);
      fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    }
    for (size_t id = 0; id < world_.primitives.size(); ++id) {
      const Primitive& p = world_.primitives[id];
      const Eigen::Vector3d lo = p.boundsMin(), hi = p.boundsMax();
      world_zmax_ = std::max(world_zmax_, hi.z());
      const int ix0 = std::max(0, static_cast<int>((lo.x() - x0_) * inv_cell_));
      const int iy0 = std::max(0, static_cast<int>((lo.y() - y0_) * inv_cell_));
      const int ix1 = std::min(nx_ - 1, static_cast<int>((hi.x() - x0_) * inv_cell_));
      const int iy1 = std::min(ny_ - 1, static_cast<int>((hi.y() - y0_) * inv_cell_));
      for (int iy = iy0; iy <= iy1; ++iy) {
        for (int ix = ix0; ix <= ix1; ++ix) {
          const size_t c = static_cast<size_t>(iy) * nx_ + ix;
          if (pass == 0) {
            ++counts[c];
            cell_zmin_[c] = std::min(cell_zmin_[c], static_cast<float>(lo.z()));
            cell_zmax_[c] = std::max(cell_zmax_[c], static_cast<float>(hi.z()));
          } else {
            cell_items_[fill[c]++] = static_cast<uint32_t>(id);
          }
        }
      }
    }
  }
  cell_ground_max_.resize(n);
  for (int iy = 0; iy < ny_; ++iy) {
    for (int ix = 0; ix < nx_; ++ix) {
      const double x = x0_ + ix / inv_cell_, y = y0_ + iy / inv_cell_;
      const Eigen::Vector2d b = world_.ground.terrainBounds(x, x + cs, y, y + cs);
      cell_ground_max_[static_cast<size_t>(iy) * nx_ + ix] = static_cast<float>(b[1] + 1e-3);
      world_zmax_ = std::max(world_zmax_, b[1]);
    }
  }
}

bool RayCaster::cellOf(double x, double y, int& ix, int& iy) const {
  const double fx = (x - x0_) * inv_cell_, fy = (y - y0_) * inv_cell_;
  if (fx < 0 || fy < 0 || fx >= nx_ || fy >= ny_) return false;
  ix = static_cast<int>(fx);
  iy = static_cast<int>(fy);
  return true;
}

const uint32_t* RayCaster::cellItems(const Eigen::Vector2d& p, size_t& count) const {
  int ix = 0, iy = 0;
  count = 0;
  if (!cellOf(p.x(), p.y(), ix, iy)) return nullptr;
  const size_t c = static_cast<size_t>(iy) * nx_ + ix;
  count = cell_start_[c + 1] - cell_start_[c];
  return cell_items_.data() + cell_start_[c];
}

bool RayCaster::insideSolid(const Eigen::Vector3d& p) const {
  size_t count = 0;
  const uint32_t* items = cellItems(p.head<2>(), count);
  for (size_t k = 0; k < count; ++k)
    if (world_.primitives[items[k]].contains(p)) return true;
  return false;
}

void RayCaster::testCell(size_t cell, const Ray& ray, Hit& hit) const {
  for (uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
    const uint32_t id = cell_items_[k];
    if (mailbox_[id] == stamp_) continue;  // already tested in an earlier column
    mailbox_[id] = stamp_;
    intersectPrimitive(world_.primitives[id], static_cast<int32_t>(id), ray, kTmin, hit);
  }
}

Hit RayCaster::cast(const Ray& ray, double max_range_m) const {
  ++ray_count_;
  if (++stamp_ == 0) {  // wrapped: old stamps could collide
    std::fill(mailbox_.begin(), mailbox_.end(), 0);
    stamp_ = 1;
  }
  Hit hit;
  hit.t = max_range_m;  // nothing beyond the range matters
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  int ix = 0, iy = 0;
  if (!cellOf(o.x(), o.y(), ix, iy)) {
    groundInSpan(ray, 0.0, max_range_m, hit);
    if (!hit.valid()) hit.t = kInf;
    return hit;
  }
  const double cs = 1.0 / inv_cell_;
  const int step_x = d.x() > 0 ? 1 : -1, step_y = d.y() > 0 ? 1 : -1;
  const double inv_dx = std::abs(d.x()) > 1e-12 ? 1.0 / std::abs(d.x()) : kInf;
  const double inv_dy = std::abs(d.y()) > 1e-12 ? 1.0 / std::abs(d.y()) : kInf;
  const double next_x = x0_ + (ix + (step_x > 0 ? 1 : 0)) * cs;
  const double next_y = y0_ + (iy + (step_y > 0 ? 1 : 0)) * cs;
  double t_max_x = std::abs(d.x()) > 1e-12 ? (next_x - o.x()) / d.x() : kInf;
  double t_max_y = std::abs(d.y()) > 1e-12 ? (next_y - o.y()) / d.y() : kInf;
  const double t_delta_x = cs * inv_dx, t_delta_y = cs * inv_dy;
  double t_enter = 0.0;
  bool ground_done = false;
  for (;;) {
    const double t_exit = std::min({t_max_x, t_max_y, max_range_m});
    const size_t c = static_cast<size_t>(iy) * nx_ + ix;
    const double za = o.z() + d.z() * t_enter, zb = o.z() + d.z() * t_exit;
    const double z_lo = std::min(za, zb), z_hi = std::max(za, zb);
    if (z_hi >= cell_zmin_[c] && z_lo <= cell_zmax_[c]) testCell(c, ray, hit);
    if (!ground_done && z_lo <= cell_ground_max_[c])
      ground_done = groundInSpan(ray, t_enter, std::min(t_exit, hit.t), hit);
    if (hit.valid() && hit.t <= t_exit) break;
    if (t_exit >= max_range_m || (d.z() >= 0 && z_lo > world_zmax_)) break;
    if (t_max_x < t_max_y) {
      ix += step_x;
      t_max_x += t_delta_x;
    } else {
      iy += step_y;
      t_max_y += t_delta_y;
    }
    t_enter = t_exit;
    if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) {  // left the grid: only terrain remains
      if (!ground_done) groundInSpan(ray, t_enter, std::min(max_range_m, hit.t), hit);
      break;
    }
  }
  if (!hit.valid()) hit.t = kInf;
  return hit;
}

Hit RayCaster::cast(const Ray& ray, double max_range_m,
                    const std::vector<Primitive>& dynamic) const {
  Hit hit = cast(ray, max_range_m);
  if (!hit.valid()) hit.t = max_range_m;
  for (size_t k = 0; k < dynamic.size(); ++k)
    intersectPrimitive(dynamic[k], kDynamicIdOffset + static_cast<int32_t>(k), ray, kTmin, hit);
  if (!hit.valid()) hit.t = kInf;
  return hit;
}

Hit RayCaster::castBruteForce(const Ray& ray, double max_range_m) const {
  Hit hit;
  hit.t = max_range_m;
  for (size_t id = 0; id < world_.primitives.size(); ++id)
    intersectPrimitive(world_.primitives[id], static_cast<int32_t>(id), ray, kTmin, hit);
  // March the terrain in small steps; the bracket is then refined like cast() does.
  double t_prev = 0.0, f_prev = groundGap(ray, 0.0);
  for (double t = 0.05; t_prev < hit.t && f_prev > 0; t += 0.05) {
    const double t1 = std::min(t, hit.t), f1 = groundGap(ray, t1);
    if (f1 <= 0) {
      setGroundHit(ray, groundRoot(ray, t_prev, f_prev, t1, f1), hit);
      break;
    }
    t_prev = t1;
    f_prev = f1;
  }
  if (!hit.valid()) hit.t = kInf;
  return hit;
}

}  // namespace ins_ndt_fdie::sim
