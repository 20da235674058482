/** @brief Attitude conventions: body FLU -> ENU quaternions inside, roll/pitch/heading (FRD/NED) at
 * the edges. */
#pragma once

#include <Eigen/Geometry>

namespace ins_ndt_fdie {

/** Roll, pitch, heading of body FRD relative to NED [deg]; heading clockwise from north. */
struct EulerNedDeg {
  double roll_deg = 0.0;
  double pitch_deg = 0.0;
  double heading_deg = 0.0;  ///< in [0, 360)
};

/** The one place that converts between the internal ENU/FLU attitude and the NED/FRD export. */
EulerNedDeg eulerNedFromEnuFlu(const Eigen::Quaterniond& q_enu_from_flu);
Eigen::Quaterniond enuFluFromEulerNed(const EulerNedDeg& euler);

/** Wraps an angle to (-180, 180] degrees. */
double wrapDeg180(double angle_deg);

}  // namespace ins_ndt_fdie
