/** @brief Conversion between body FLU -> ENU quaternions and FRD/NED roll, pitch, heading. */
#include <ins_ndt_fdie/attitude.h>

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr double kDegToRad = M_PI / 180.0;

/** v_ned = kNedFromEnu * v_enu (swap E/N, negate U); it is its own inverse. */
Eigen::Matrix3d nedFromEnu() {
  Eigen::Matrix3d m;
  m << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return m;
}

/** v_flu = kFluFromFrd * v_frd (negate y and z); its own inverse. */
Eigen::Matrix3d fluFromFrd() { return Eigen::Vector3d(1, -1, -1).asDiagonal(); }

}  // namespace

double wrapDeg180(double angle_deg) {
  double a = std::fmod(angle_deg + 180.0, 360.0);
  if (a <= 0.0) a += 360.0;
  return a - 180.0;
}

EulerNedDeg eulerNedFromEnuFlu(const Eigen::Quaterniond& q_enu_from_flu) {
  const Eigen::Matrix3d r_ned_frd =
      nedFromEnu() * q_enu_from_flu.normalized().toRotationMatrix() * fluFromFrd();
  // R = Rz(heading) Ry(pitch) Rx(roll)
  EulerNedDeg e;
  e.pitch_deg = -std::asin(std::clamp(r_ned_frd(2, 0), -1.0, 1.0)) * kRadToDeg;
  e.roll_deg = std::atan2(r_ned_frd(2, 1), r_ned_frd(2, 2)) * kRadToDeg;
  double heading = std::atan2(r_ned_frd(1, 0), r_ned_frd(0, 0)) * kRadToDeg;
  if (heading < 0.0) heading += 360.0;
  if (heading >= 360.0) heading -= 360.0;
  e.heading_deg = heading;
  return e;
}

Eigen::Quaterniond enuFluFromEulerNed(const EulerNedDeg& euler) {
  const Eigen::Matrix3d r_ned_frd =
      (Eigen::AngleAxisd(euler.heading_deg * kDegToRad, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(euler.pitch_deg * kDegToRad, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(euler.roll_deg * kDegToRad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Matrix3d r_enu_flu = nedFromEnu() * r_ned_frd * fluFromFrd();
  return Eigen::Quaterniond(r_enu_flu).normalized();
}

}  // namespace ins_ndt_fdie
