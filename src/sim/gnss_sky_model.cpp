/** @brief GNSS sky model: ray-cast visibility, facade reflections, DOP and the NLOS bias. */
#include "gnss_sky_model.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>

namespace ins_ndt_fdie::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
/** A surface counts as a facade (can reflect a satellite signal) when its normal is this level. */
constexpr double kMaxFacadeNormalUp = 0.3;
/** Offset of a reflection point from the facade before the check ray (avoids self-hits) [m]. */
constexpr double kReflectionStandoff_m = 0.05;

/** Elevation weighting floor: sin(el) below it counts as this (horizon satellites). */
constexpr double kMinSinElevation = 0.1;

/**
 * The receiver's weighted least-squares rows sqrt(w) [-u, 1] (position + clock) of the
 * tracked satellites, with the usual elevation weighting w = sin^2(el): low satellites, the
 * ones most often reflected, count less (as in receivers' own solutions).
 */
Eigen::MatrixXd weightedGeometryMatrix(const std::vector<Eigen::Vector3d>& unit_enu) {
  Eigen::MatrixXd h(static_cast<Eigen::Index>(unit_enu.size()), 4);
  for (size_t i = 0; i < unit_enu.size(); ++i) {
    const double sqrt_weight = std::max(unit_enu[i].z(), kMinSinElevation);
    h.row(static_cast<Eigen::Index>(i)) << -sqrt_weight * unit_enu[i].transpose(), sqrt_weight;
  }
  return h;
}

/** Extra path length of a blocked satellite's facade reflection, or < 0 when none. */
double reflectionExtraPath_m(const RayCaster& caster, const Eigen::Vector3d& antenna_enu_m,
                             const Eigen::Vector3d& to_satellite, const GnssSimParams& params) {
  Ray probe;
  probe.origin = antenna_enu_m;
  probe.direction = Eigen::Vector3d(-to_satellite.x(), -to_satellite.y(), to_satellite.z());
  const Hit facade = caster.cast(probe, params.reflector_max_distance_m);
  if (!facade.valid() || std::abs(facade.normal.z()) > kMaxFacadeNormalUp) return -1.0;
  Ray to_sky;
  to_sky.origin = probe.origin + facade.t * probe.direction + kReflectionStandoff_m * facade.normal;
  to_sky.direction = to_satellite;
  if (caster.cast(to_sky, params.sky_ray_max_range_m).valid()) return -1.0;
  return facade.t * (1.0 - probe.direction.dot(to_satellite));  // = 2 d cos^2(el)
}

}  // namespace

GnssSimParams loadGnssSimParams(const mrpt::containers::yaml& section, const std::string& context) {
  mrpt::containers::yaml node = section;
  mrpt::containers::yaml faults;
  if (node.isMap() && node.has("faults")) {
    faults = mrpt::containers::yaml(node.asMap().at(mrpt::containers::yaml::node_t("faults")));
    node.asMap().erase(mrpt::containers::yaml::node_t("faults"));
  }
  GnssSimParams p = loadParams<GnssSimParams>(node, context);
  p.faults = parseGnssFaults(faults, context + ": faults");
  if (p.nlos_min_jump_m > p.nlos_max_jump_m)
    throw ConfigError(context + ": nlos_min_jump_m (" + std::to_string(p.nlos_min_jump_m) +
                      ") must not exceed nlos_max_jump_m (" + std::to_string(p.nlos_max_jump_m) +
                      ")");
  return p;
}

Eigen::Vector3d SatelliteDirection::unitEnu() const {
  const double az = azimuth_deg * kDegToRad, el = elevation_deg * kDegToRad;
  return {std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el)};
}

std::vector<SatelliteDirection> makeSky(int count, double elevation_mask_deg, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double sin_mask = std::sin(elevation_mask_deg * kDegToRad);
  std::vector<SatelliteDirection> sky;
  for (int i = 0; i < count; ++i) {
    SatelliteDirection s;
    s.azimuth_deg = (i + uniform(rng)) * 360.0 / count;
    s.elevation_deg = std::asin(sin_mask + (1.0 - sin_mask) * uniform(rng)) / kDegToRad;
    sky.push_back(s);
  }
  return sky;
}

bool dilutionOfPrecision(const std::vector<Eigen::Vector3d>& unit_enu, double& hdop, double& vdop) {
  if (unit_enu.size() < 4) return false;
  const Eigen::MatrixXd h = weightedGeometryMatrix(unit_enu);
  const Eigen::Matrix4d normal = h.transpose() * h;
  Eigen::FullPivLU<Eigen::Matrix4d> lu(normal);
  if (!lu.isInvertible() || lu.rcond() < 1e-9) return false;
  const Eigen::Matrix4d q = lu.inverse();
  hdop = std::sqrt(q(0, 0) + q(1, 1));
  vdop = std::sqrt(q(2, 2));
  return std::isfinite(hdop) && std::isfinite(vdop);
}

SkyObservation observeSky(const RayCaster& caster, const Eigen::Vector3d& antenna_enu_m,
                          const std::vector<SatelliteDirection>& sky, const GnssSimParams& params) {
  SkyObservation out;
  std::vector<Eigen::Vector3d> tracked;
  std::vector<double> extra_path_m;
  for (const SatelliteDirection& satellite : sky) {
    Ray ray;
    ray.origin = antenna_enu_m;
    ray.direction = satellite.unitEnu();
    if (!caster.cast(ray, params.sky_ray_max_range_m).valid()) {
      ++out.visible;
      tracked.push_back(ray.direction);
      extra_path_m.push_back(0.0);
      continue;
    }
    const double extra = reflectionExtraPath_m(caster, antenna_enu_m, ray.direction, params);
    if (extra < 0.0) {
      ++out.blocked;
      continue;
    }
    ++out.nlos;
    tracked.push_back(ray.direction);
    extra_path_m.push_back(extra);
  }
  out.has_fix = dilutionOfPrecision(tracked, out.hdop, out.vdop);
  if (!out.has_fix) {
    out.hdop = out.vdop = 0.0;
    return out;
  }
  const Eigen::MatrixXd h = weightedGeometryMatrix(tracked);
  Eigen::VectorXd b(static_cast<Eigen::Index>(tracked.size()));
  for (size_t i = 0; i < tracked.size(); ++i)  // the same sqrt(w) as the rows
    b(static_cast<Eigen::Index>(i)) = std::max(tracked[i].z(), kMinSinElevation) * extra_path_m[i];
  const Eigen::Vector4d solution = (h.transpose() * h).ldlt().solve(h.transpose() * b);
  out.nlos_bias_enu_m = solution.head<3>();
  return out;
}

Eigen::Vector3d limitNlosBias(const Eigen::Vector3d& bias_enu_m, const GnssSimParams& params) {
  const double magnitude = bias_enu_m.norm();
  if (magnitude <= params.nlos_max_jump_m) return bias_enu_m;
  return bias_enu_m * (params.nlos_max_jump_m / magnitude);
}

}  // namespace ins_ndt_fdie::sim
