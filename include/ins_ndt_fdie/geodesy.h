/** @brief WGS84 geodesy: the local ENU datum of frame `map`, ECEF conversions (GeographicLib). */
#pragma once

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>

namespace GeographicLib {
class LocalCartesian;
}

namespace ins_ndt_fdie {

struct Geodetic {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;  ///< above the WGS84 ellipsoid
};

/** WGS84 geodetic -> ECEF [m]. */
Eigen::Vector3d geodeticToEcef(const Geodetic& g);
/** ECEF [m] -> WGS84 geodetic. */
Geodetic ecefToGeodetic(const Eigen::Vector3d& ecef_m);
/** Rotation taking ECEF vectors into the local ENU axes at `g`. */
Eigen::Matrix3d ecefToEnuRotation(const Geodetic& g);
/** Displacement `to - from` expressed in the local ENU axes at `from` [m]. */
Eigen::Vector3d enuDifference(const Geodetic& from, const Geodetic& to);

/**
 * The origin of the local ENU frame `map`. Either loaded from a map_origin.yaml file
 * (`latitude_deg`, `longitude_deg`, `height_m`) or set from the first valid GNSS fix.
 * Copies share the same origin, so every plugin of a pipeline sees one datum.
 */
class Datum {
 public:
  Datum();
  /** Reads maps/map_origin.yaml-style files; throws ConfigError naming file and key. */
  static Datum fromFile(const std::string& path);
  static Datum fromOrigin(const Geodetic& origin);

  bool isSet() const;
  /** Sets the origin if it is not set yet; returns true when this call set it. */
  bool setIfUnset(const Geodetic& origin);
  /** Throws std::logic_error when not set. */
  const Geodetic& origin() const;

  Eigen::Vector3d toEnu(const Geodetic& g) const;
  Geodetic toGeodetic(const Eigen::Vector3d& enu_m) const;

 private:
  struct Shared;
  std::shared_ptr<Shared> shared_;
};

}  // namespace ins_ndt_fdie
