/** @brief Exact ray intersections with yawed boxes (slabs), vertical cylinders and spheres. */
#include "primitives.h"

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie::sim {

Primitive makeBox(const Eigen::Vector3d& center_m, const Eigen::Vector3d& size_m, double yaw_rad,
                  float reflectivity, Category category) {
  Primitive p;
  p.kind = PrimitiveKind::kBox;
  p.center_m = center_m;
  p.half_extent_m = 0.5 * size_m;
  p.cos_yaw = std::cos(yaw_rad);
  p.sin_yaw = std::sin(yaw_rad);
  p.reflectivity = reflectivity;
  p.category = static_cast<uint8_t>(category);
  return p;
}

Primitive makeCylinder(const Eigen::Vector3d& base_center_m, double radius_m, double height_m,
                       float reflectivity, Category category) {
  Primitive p;
  p.kind = PrimitiveKind::kCylinder;
  p.center_m = base_center_m + Eigen::Vector3d(0, 0, 0.5 * height_m);
  p.half_extent_m = Eigen::Vector3d(radius_m, radius_m, 0.5 * height_m);
  p.radius_m = radius_m;
  p.reflectivity = reflectivity;
  p.category = static_cast<uint8_t>(category);
  return p;
}

Primitive makeSphere(const Eigen::Vector3d& center_m, double radius_m, float reflectivity,
                     Category category) {
  Primitive p;
  p.kind = PrimitiveKind::kSphere;
  p.center_m = center_m;
  p.half_extent_m = Eigen::Vector3d::Constant(radius_m);
  p.radius_m = radius_m;
  p.reflectivity = reflectivity;
  p.category = static_cast<uint8_t>(category);
  return p;
}

Eigen::Vector3d Primitive::boundsMin() const {
  if (kind != PrimitiveKind::kBox) return center_m - half_extent_m;
  const double ex = std::abs(cos_yaw) * half_extent_m.x() + std::abs(sin_yaw) * half_extent_m.y();
  const double ey = std::abs(sin_yaw) * half_extent_m.x() + std::abs(cos_yaw) * half_extent_m.y();
  return center_m - Eigen::Vector3d(ex, ey, half_extent_m.z());
}

Eigen::Vector3d Primitive::boundsMax() const { return 2.0 * center_m - boundsMin(); }

bool Primitive::contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - center_m;
  switch (kind) {
    case PrimitiveKind::kBox: {
      const double lx = cos_yaw * d.x() + sin_yaw * d.y();
      const double ly = -sin_yaw * d.x() + cos_yaw * d.y();
      return std::abs(lx) <= half_extent_m.x() && std::abs(ly) <= half_extent_m.y() &&
             std::abs(d.z()) <= half_extent_m.z();
    }
    case PrimitiveKind::kCylinder:
      return d.head<2>().squaredNorm() <= radius_m * radius_m &&
             std::abs(d.z()) <= half_extent_m.z();
    case PrimitiveKind::kSphere:
      return d.squaredNorm() <= radius_m * radius_m;
  }
  return false;
}

bool intersectBox(const Primitive& box, const Ray& ray, double t_min, double t_best, double& t,
                  Eigen::Vector3d& normal) {
  // Slab test in the box frame: rotate origin offset and direction by -yaw.
  const Eigen::Vector3d d = ray.origin - box.center_m;
  const double o[3] = {box.cos_yaw * d.x() + box.sin_yaw * d.y(),
                       -box.sin_yaw * d.x() + box.cos_yaw * d.y(), d.z()};
  const Eigen::Vector3d& w = ray.direction;
  const double v[3] = {box.cos_yaw * w.x() + box.sin_yaw * w.y(),
                       -box.sin_yaw * w.x() + box.cos_yaw * w.y(), w.z()};
  double t_enter = -std::numeric_limits<double>::infinity();
  double t_exit = std::numeric_limits<double>::infinity();
  int enter_axis = -1;
  double enter_sign = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double h = box.half_extent_m[a];
    if (std::abs(v[a]) < 1e-15) {
      if (std::abs(o[a]) > h) return false;  // parallel to and outside this slab
      continue;
    }
    const double inv = 1.0 / v[a];
    double t0 = (-h - o[a]) * inv, t1 = (h - o[a]) * inv;
    const double sign = v[a] > 0 ? -1.0 : 1.0;  // the entered face faces the origin
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_enter) {
      t_enter = t0;
      enter_axis = a;
      enter_sign = sign;
    }
    t_exit = std::min(t_exit, t1);
    if (t_enter > t_exit) return false;
  }
  // Only entering surfaces count: a ray starting inside a solid sees nothing of it.
  if (enter_axis < 0 || t_enter <= t_min || t_enter >= t_best) return false;
  t = t_enter;
  Eigen::Vector3d n_local = Eigen::Vector3d::Zero();
  n_local[enter_axis] = enter_sign;
  normal = Eigen::Vector3d(box.cos_yaw * n_local.x() - box.sin_yaw * n_local.y(),
                           box.sin_yaw * n_local.x() + box.cos_yaw * n_local.y(), n_local.z());
  return true;
}

bool intersectCylinder(const Primitive& cyl, const Ray& ray, double t_min, double t_best, double& t,
                       Eigen::Vector3d& normal) {
  const Eigen::Vector3d d = ray.origin - cyl.center_m;
  const Eigen::Vector3d& w = ray.direction;
  const double h = cyl.half_extent_m.z(), r = cyl.radius_m;
  // Side: |(d + t w)_xy|^2 = r^2.
  const double a = w.x() * w.x() + w.y() * w.y();
  if (a > 1e-15) {
    const double b = d.x() * w.x() + d.y() * w.y();
    const double c = d.x() * d.x() + d.y() * d.y() - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double t_side = (-b - std::sqrt(disc)) / a;
      const double z = d.z() + t_side * w.z();
      if (t_side > t_min && t_side < t_best && std::abs(z) <= h) {
        t = t_side;
        normal = Eigen::Vector3d(d.x() + t * w.x(), d.y() + t * w.y(), 0.0) / r;
        return true;
      }
    }
  }
  // Caps: the plane z = +-h inside the disc, entered from outside.
  if (std::abs(w.z()) < 1e-15) return false;
  const double cap_z = d.z() > 0 ? h : -h;
  const double t_cap = (cap_z - d.z()) / w.z();
  if (t_cap <= t_min || t_cap >= t_best || std::abs(d.z()) <= h) return false;
  const double x = d.x() + t_cap * w.x(), y = d.y() + t_cap * w.y();
  if (x * x + y * y > r * r) return false;
  t = t_cap;
  normal = Eigen::Vector3d(0, 0, cap_z > 0 ? 1.0 : -1.0);
  return true;
}

bool intersectSphere(const Primitive& sphere, const Ray& ray, double t_min, double t_best,
                     double& t, Eigen::Vector3d& normal) {
  const Eigen::Vector3d d = ray.origin - sphere.center_m;
  const double b = d.dot(ray.direction);
  const double c = d.squaredNorm() - sphere.radius_m * sphere.radius_m;
  const double disc = b * b - c;
  if (disc < 0.0) return false;
  const double t_near = -b - std::sqrt(disc);
  if (t_near <= t_min || t_near >= t_best) return false;
  t = t_near;
  normal = (d + t * ray.direction) / sphere.radius_m;
  return true;
}

bool intersectPrimitive(const Primitive& p, int32_t id, const Ray& ray, double t_min, Hit& hit) {
  double t = 0.0;
  Eigen::Vector3d n;
  bool found = false;
  switch (p.kind) {
    case PrimitiveKind::kBox:
      found = intersectBox(p, ray, t_min, hit.t, t, n);
      break;
    case PrimitiveKind::kCylinder:
      found = intersectCylinder(p, ray, t_min, hit.t, t, n);
      break;
    case PrimitiveKind::kSphere:
      found = intersectSphere(p, ray, t_min, hit.t, t, n);
      break;
  }
  if (!found) return false;
  hit.t = t;
  hit.normal = n;
  hit.primitive_id = id;
  hit.reflectivity = p.reflectivity;
  return true;
}

}  // namespace ins_ndt_fdie::sim
