/** @brief ENU/FLU <-> NED/FRD conversions at the filter boundary, map-frame outputs. */
#include "frame_boundary.h"

#include <ins_ndt_fdie/earth_model.h>

#include <cmath>

namespace ins_ndt_fdie::ins {
namespace {

/** ENU <-> NED axis swap (a proper rotation, its own inverse). */
Eigen::Matrix3d enuNedSwap() {
  Eigen::Matrix3d t;
  t << 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0;
  return t;
}

/** FLU <-> FRD: rotation by pi about x. */
Eigen::Matrix3d fluFrdFlip() { return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal(); }

Eigen::Matrix3d rowMajor3(const std::vector<double>& m) {
  Eigen::Matrix3d out;
  out << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return out;
}

}  // namespace

Eigen::Vector3d frdFromFlu(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }
Eigen::Vector3d nedFromEnu(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }

Eigen::Matrix3d nedFromEnuCovariance(const Eigen::Matrix3d& covariance_enu) {
  const Eigen::Matrix3d t = enuNedSwap();
  return t * covariance_enu * t.transpose();
}

Eigen::Quaterniond nedFrdFromEnuFlu(const Eigen::Quaterniond& q_enu_from_flu) {
  const Eigen::Matrix3d c = enuNedSwap() * q_enu_from_flu.toRotationMatrix() * fluFrdFlip();
  return Eigen::Quaterniond(c).normalized();
}

Eigen::Quaterniond enuFluFromNedFrd(const Eigen::Quaterniond& q_ned_from_frd) {
  const Eigen::Matrix3d c = enuNedSwap() * q_ned_from_frd.toRotationMatrix() * fluFrdFlip();
  return Eigen::Quaterniond(c).normalized();
}

ImuRatesFrd imuRatesFromSample(const ImuSample& sample) {
  ImuRatesFrd rates;
  rates.t = sample.t;
  rates.specific_force_frd_mps2 = frdFromFlu(sample.specific_force_mps2);
  rates.angular_rate_frd_radps = frdFromFlu(sample.angular_rate_radps);
  return rates;
}

GeodeticRad geodeticRadFromDeg(double latitude_deg, double longitude_deg, double height_m) {
  return {latitude_deg * kDegToRad, longitude_deg * kDegToRad, height_m};
}

Eigen::Matrix3d vehicleFromImuFrd(const std::vector<double>& rpy_deg) {
  const Eigen::Matrix3d base_from_imu_flu =
      (Eigen::AngleAxisd(rpy_deg.at(2) * kDegToRad, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(rpy_deg.at(1) * kDegToRad, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rpy_deg.at(0) * kDegToRad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return fluFrdFlip() * base_from_imu_flu * fluFrdFlip();
}

MapFrame::MapFrame(const Geodetic& origin)
    : local_cartesian_(origin.latitude_deg, origin.longitude_deg, origin.height_m) {}

Eigen::Vector3d MapFrame::positionEnu(const InsState& s) const {
  Eigen::Vector3d enu;
  local_cartesian_.Forward(s.latitude_rad / kDegToRad, s.longitude_rad / kDegToRad, s.height_m,
                           enu.x(), enu.y(), enu.z());
  return enu;
}

Eigen::Matrix3d MapFrame::mapFromLocalNed(const InsState& s) const {
  std::vector<double> m(9);
  double x, y, z;
  local_cartesian_.Forward(s.latitude_rad / kDegToRad, s.longitude_rad / kDegToRad, s.height_m, x,
                           y, z, m);
  return rowMajor3(m) * enuNedSwap();
}

NavState MapFrame::toNavState(const InsState& s, const CovarianceMatrix& covariance) const {
  NavState nav;
  nav.t = s.t;
  nav.position_enu_m = positionEnu(s);
  const Eigen::Matrix3d map_from_ned = mapFromLocalNed(s);
  nav.velocity_enu_mps = map_from_ned * s.velocity_ned_mps;
  const Eigen::Matrix3d c_map_flu =
      map_from_ned * s.q_ned_from_frd.toRotationMatrix() * fluFrdFlip();
  nav.attitude = Eigen::Quaterniond(c_map_flu).normalized();
  Eigen::Matrix<double, 9, 9> rotation = Eigen::Matrix<double, 9, 9>::Zero();
  for (int block = 0; block < 3; ++block) rotation.block<3, 3>(3 * block, 3 * block) = map_from_ned;
  nav.covariance = rotation * covariance.topLeftCorner<9, 9>() * rotation.transpose();
  return nav;
}

GeodeticRad MapFrame::geodeticOf(const Eigen::Vector3d& p) const {
  double lat_deg, lon_deg, h;
  local_cartesian_.Reverse(p.x(), p.y(), p.z(), lat_deg, lon_deg, h);
  return {lat_deg * kDegToRad, lon_deg * kDegToRad, h};
}

InsState MapFrame::fromNavState(const NavState& nav, const InsState& errors_from) const {
  InsState s = errors_from;
  s.t = nav.t;
  const GeodeticRad g = geodeticOf(nav.position_enu_m);
  s.latitude_rad = g.latitude_rad;
  s.longitude_rad = g.longitude_rad;
  s.height_m = g.height_m;
  const Eigen::Matrix3d ned_from_map = mapFromLocalNed(s).transpose();
  s.velocity_ned_mps = ned_from_map * nav.velocity_enu_mps;
  s.q_ned_from_frd =
      Eigen::Quaterniond(ned_from_map * nav.attitude.toRotationMatrix() * fluFrdFlip())
          .normalized();
  return s;
}

Measurement MapFrame::poseMeasurementFromMap(const InsState& s, const Eigen::Vector3d& p_enu,
                                             const Eigen::Quaterniond& q_enu_from_flu,
                                             const Eigen::Matrix<double, 6, 6>& cov_map) const {
  const GeodeticRad g = geodeticOf(p_enu);
  InsState at_measurement = s;
  at_measurement.latitude_rad = g.latitude_rad;
  at_measurement.longitude_rad = g.longitude_rad;
  at_measurement.height_m = g.height_m;
  const Eigen::Matrix3d ned_from_map = mapFromLocalNed(at_measurement).transpose();
  const Eigen::Quaterniond q_ned_frd(ned_from_map * q_enu_from_flu.toRotationMatrix() *
                                     fluFrdFlip());
  Eigen::Matrix<double, 6, 6> rotation = Eigen::Matrix<double, 6, 6>::Zero();
  rotation.topLeftCorner<3, 3>() = ned_from_map;
  rotation.bottomRightCorner<3, 3>() = ned_from_map;
  return poseMeasurement(s, g, q_ned_frd.normalized(), rotation * cov_map * rotation.transpose());
}

}  // namespace ins_ndt_fdie::ins
