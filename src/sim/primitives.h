/** @brief Geometric primitives of the simulated world and their exact ray intersections. */
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <limits>

namespace ins_ndt_fdie::sim {

/** A ray with unit direction; hits are accepted for t in (t_min, t_max]. */
struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< unit length
};

/** Nearest intersection; `primitive_id` < 0 for the ground, kNoHit when nothing was hit. */
struct Hit {
  static constexpr int32_t kNoHit = -2;
  static constexpr int32_t kGround = -1;
  double t = std::numeric_limits<double>::infinity();  ///< [m] distance along the ray
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< unit, facing the ray origin
  int32_t primitive_id = kNoHit;
  float reflectivity = 0.f;  ///< [0, 1]
  bool valid() const { return primitive_id != kNoHit; }
};

enum class PrimitiveKind : uint8_t { kBox, kCylinder, kSphere };

/**
 * One solid: a box yawed about the vertical (axis-aligned when yaw = 0), a vertical cylinder
 * or a sphere. One plain struct for all kinds keeps the ray caster's inner loop branch-light.
 */
struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kBox;
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extent_m = Eigen::Vector3d::Ones();  ///< box: local half sizes; cylinder: z
  double cos_yaw = 1.0, sin_yaw = 0.0;                      ///< box local x axis in ENU
  double radius_m = 1.0;                                    ///< cylinder and sphere
  float reflectivity = 0.5f;
  uint8_t category = 0;  ///< a Category, for truth labels and intensity

  /** World-frame axis-aligned bounds. */
  Eigen::Vector3d boundsMin() const;
  Eigen::Vector3d boundsMax() const;
  bool contains(const Eigen::Vector3d& p) const;
};

/** What a primitive represents (truth labels of points, intensity styles). */
enum class Category : uint8_t {
  kBuilding,
  kFacadeRelief,
  kWall,
  kPole,
  kTrunk,
  kCrown,
  kParkedCar,
  kBridge,
  kTunnel,
  kMovingVehicle,
  kPedestrian,
  kOther
};

Primitive makeBox(const Eigen::Vector3d& center_m, const Eigen::Vector3d& size_m, double yaw_rad,
                  float reflectivity, Category category);
Primitive makeCylinder(const Eigen::Vector3d& base_center_m, double radius_m, double height_m,
                       float reflectivity, Category category);
Primitive makeSphere(const Eigen::Vector3d& center_m, double radius_m, float reflectivity,
                     Category category);

/** Exact intersections; return true and fill t (> t_min, < t_best) and the outward normal. */
bool intersectBox(const Primitive& box, const Ray& ray, double t_min, double t_best, double& t,
                  Eigen::Vector3d& normal);
bool intersectCylinder(const Primitive& cyl, const Ray& ray, double t_min, double t_best, double& t,
                       Eigen::Vector3d& normal);
bool intersectSphere(const Primitive& sphere, const Ray& ray, double t_min, double t_best,
                     double& t, Eigen::Vector3d& normal);
/** Dispatches on the kind; updates `hit` when a nearer intersection exists. */
bool intersectPrimitive(const Primitive& p, int32_t id, const Ray& ray, double t_min, Hit& hit);

}  // namespace ins_ndt_fdie::sim
