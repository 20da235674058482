/** @brief WGS84 Earth model shared by the strapdown mechanization and the IMU simulator. */
#pragma once

#include <Eigen/Core>

#include <cmath>

namespace ins_ndt_fdie::ins {

constexpr double kWgs84SemiMajorAxis_m = 6378137.0;
constexpr double kWgs84Flattening = 1.0 / 298.257223563;
constexpr double kWgs84EccentricitySquared = kWgs84Flattening * (2.0 - kWgs84Flattening);
constexpr double kEarthRotationRate_radps = 7.292115e-5;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

/** Meridian (M) and prime-vertical (N) radii of curvature at a latitude [m]. */
struct EarthRadii {
  double meridian_m = 0.0;
  double prime_vertical_m = 0.0;
};

inline EarthRadii earthRadii(double latitude_rad) {
  const double sin_lat = std::sin(latitude_rad);
  const double w_squared = 1.0 - kWgs84EccentricitySquared * sin_lat * sin_lat;
  const double w = std::sqrt(w_squared);
  EarthRadii radii;
  radii.prime_vertical_m = kWgs84SemiMajorAxis_m / w;
  radii.meridian_m = kWgs84SemiMajorAxis_m * (1.0 - kWgs84EccentricitySquared) / (w_squared * w);
  return radii;
}

/**
 * Magnitude of WGS84 normal gravity [m/s²] (Somigliana on the ellipsoid with the usual
 * second-order height terms, as in Shin 2005 / KF-GINS). It points along the ellipsoid
 * normal (NED down). The simulator uses the same function, so the generated IMU and the
 * mechanization share one Earth model; a test compares it with GeographicLib::NormalGravity.
 */
inline double normalGravity_mps2(double latitude_rad, double height_m) {
  const double s2 = std::sin(latitude_rad) * std::sin(latitude_rad);
  const double s4 = s2 * s2;
  return 9.7803267715 * (1.0 + 0.0052790414 * s2 + 0.0000232718 * s4) +
         height_m * (0.0000000043977311 * s2 - 0.0000030876910891) +
         0.0000000000007211 * height_m * height_m;
}

/** Vertical gravity gradient dg/dh [1/s²] used by the error model (about -2g/R). */
inline double normalGravityHeightGradient_per_s2(double latitude_rad, double height_m) {
  const double s2 = std::sin(latitude_rad) * std::sin(latitude_rad);
  return (0.0000000043977311 * s2 - 0.0000030876910891) + 2.0 * 0.0000000000007211 * height_m;
}

/** Earth rotation rate in NED at a latitude [rad/s]. */
inline Eigen::Vector3d earthRateNed_radps(double latitude_rad) {
  return {kEarthRotationRate_radps * std::cos(latitude_rad), 0.0,
          -kEarthRotationRate_radps * std::sin(latitude_rad)};
}

/** Transport rate (rotation of NED w.r.t. the Earth) for a NED ground velocity [rad/s]. */
inline Eigen::Vector3d transportRateNed_radps(double latitude_rad, double height_m,
                                              const Eigen::Vector3d& velocity_ned_mps,
                                              const EarthRadii& radii) {
  const double rn = radii.prime_vertical_m + height_m;
  const double rm = radii.meridian_m + height_m;
  return {velocity_ned_mps.y() / rn, -velocity_ned_mps.x() / rm,
          -velocity_ned_mps.y() * std::tan(latitude_rad) / rn};
}

/** Skew-symmetric cross-product matrix: skew(a) * b = a x b. */
inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

}  // namespace ins_ndt_fdie::ins
