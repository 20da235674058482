/** @brief WGS84 conversions and the shared local ENU datum, on GeographicLib. */
#include <ins_ndt_fdie/config.h>
#include <ins_ndt_fdie/geodesy.h>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>
#include <mutex>
#include <stdexcept>

namespace ins_ndt_fdie {

Eigen::Vector3d geodeticToEcef(const Geodetic& g) {
  Eigen::Vector3d ecef;
  GeographicLib::Geocentric::WGS84().Forward(g.latitude_deg, g.longitude_deg, g.height_m, ecef.x(),
                                             ecef.y(), ecef.z());
  return ecef;
}

Geodetic ecefToGeodetic(const Eigen::Vector3d& ecef_m) {
  Geodetic g;
  GeographicLib::Geocentric::WGS84().Reverse(ecef_m.x(), ecef_m.y(), ecef_m.z(), g.latitude_deg,
                                             g.longitude_deg, g.height_m);
  return g;
}

Eigen::Matrix3d ecefToEnuRotation(const Geodetic& g) {
  const double lat = g.latitude_deg * M_PI / 180.0, lon = g.longitude_deg * M_PI / 180.0;
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  Eigen::Matrix3d r;
  r << -so, co, 0,             //
      -sl * co, -sl * so, cl,  //
      cl * co, cl * so, sl;
  return r;
}

Eigen::Vector3d enuDifference(const Geodetic& from, const Geodetic& to) {
  return ecefToEnuRotation(from) * (geodeticToEcef(to) - geodeticToEcef(from));
}

struct Datum::Shared {
  std::mutex mutex;
  bool is_set = false;
  Geodetic origin;
  GeographicLib::LocalCartesian local;
};

Datum::Datum() : shared_(std::make_shared<Shared>()) {}

Datum Datum::fromOrigin(const Geodetic& origin) {
  Datum d;
  d.setIfUnset(origin);
  return d;
}

Datum Datum::fromFile(const std::string& path) {
  const auto y = loadYamlFile(path);
  Geodetic g;
  ParamLoader loader(y, path);
  loader.number("latitude_deg", g.latitude_deg, -90.0, 90.0);
  loader.number("longitude_deg", g.longitude_deg, -180.0, 180.0);
  loader.number("height_m", g.height_m, -1000.0, 10000.0);
  loader.finish();
  if (!loader.missingKeys().empty())
    throw ConfigError(path + ": key '" + loader.missingKeys().front() + "' is required");
  return fromOrigin(g);
}

bool Datum::isSet() const {
  std::lock_guard<std::mutex> lock(shared_->mutex);
  return shared_->is_set;
}

bool Datum::setIfUnset(const Geodetic& origin) {
  std::lock_guard<std::mutex> lock(shared_->mutex);
  if (shared_->is_set) return false;
  if (!std::isfinite(origin.latitude_deg) || !std::isfinite(origin.longitude_deg) ||
      !std::isfinite(origin.height_m) || std::abs(origin.latitude_deg) > 90.0)
    throw std::invalid_argument("Datum: the origin is not a valid geodetic position");
  shared_->origin = origin;
  shared_->local.Reset(origin.latitude_deg, origin.longitude_deg, origin.height_m);
  shared_->is_set = true;
  return true;
}

const Geodetic& Datum::origin() const {
  if (!isSet()) throw std::logic_error("Datum: the origin is not set yet");
  return shared_->origin;
}

Eigen::Vector3d Datum::toEnu(const Geodetic& g) const {
  if (!isSet()) throw std::logic_error("Datum: the origin is not set yet");
  Eigen::Vector3d enu;
  shared_->local.Forward(g.latitude_deg, g.longitude_deg, g.height_m, enu.x(), enu.y(), enu.z());
  return enu;
}

Geodetic Datum::toGeodetic(const Eigen::Vector3d& enu_m) const {
  if (!isSet()) throw std::logic_error("Datum: the origin is not set yet");
  Geodetic g;
  shared_->local.Reverse(enu_m.x(), enu_m.y(), enu_m.z(), g.latitude_deg, g.longitude_deg,
                         g.height_m);
  return g;
}

}  // namespace ins_ndt_fdie
