/** @brief The one place converting ENU/FLU (map, ROS) to and from internal NED/FRD. */
#pragma once

#include "error_state_ekf.h"
#include "ins_state.h"
#include "measurement_models.h"
#include "strapdown.h"

#include <ins_ndt_fdie/geodesy.h>
#include <ins_ndt_fdie/types.h>

#include <GeographicLib/LocalCartesian.hpp>

#include <vector>

namespace ins_ndt_fdie::ins {

/** FLU <-> FRD (and ENU <-> NED is the swap T): both are their own inverse. */
Eigen::Vector3d frdFromFlu(const Eigen::Vector3d& v_flu);
Eigen::Vector3d nedFromEnu(const Eigen::Vector3d& v_enu);
Eigen::Matrix3d nedFromEnuCovariance(const Eigen::Matrix3d& covariance_enu);
/** q_ned_from_frd from q_enu_from_flu (and back). */
Eigen::Quaterniond nedFrdFromEnuFlu(const Eigen::Quaterniond& q_enu_from_flu);
Eigen::Quaterniond enuFluFromNedFrd(const Eigen::Quaterniond& q_ned_from_frd);

/** A ROS-convention IMU sample in the internal FRD frame. */
ImuRatesFrd imuRatesFromSample(const ImuSample& sample);

GeodeticRad geodeticRadFromDeg(double latitude_deg, double longitude_deg, double height_m);

/**
 * Boresight from tf-style mounting angles of imu_link in base_link (FLU, roll-pitch-yaw
 * applied as Rz(yaw) Ry(pitch) Rx(roll)), as the FRD rotation vehicle <- IMU.
 */
Eigen::Matrix3d vehicleFromImuFrd(const std::vector<double>& imu_mounting_rpy_flu_deg);

/**
 * Conversions to and from the `map` ENU frame at a datum. Velocity, attitude and covariance are
 * rotated from the local level at the vehicle into the datum's ENU axes (they differ by the
 * Earth-curvature angle, ~0.5 arcmin per km), so map-frame outputs are exactly Cartesian.
 */
class MapFrame {
 public:
  explicit MapFrame(const Geodetic& origin);

  Eigen::Vector3d positionEnu(const InsState& state) const;
  /** NavState of the body (IMU) frame; covariance = position, velocity, attitude error (map). */
  NavState toNavState(const InsState& state, const CovarianceMatrix& covariance) const;
  /** The nominal state of a map-frame NavState (IMU errors left as in `errors_from`). */
  InsState fromNavState(const NavState& nav, const InsState& errors_from) const;
  /** Rotation map ENU <- local NED at the point (for vectors and small-angle errors). */
  Eigen::Matrix3d mapFromLocalNed(const InsState& state) const;
  GeodeticRad geodeticOf(const Eigen::Vector3d& position_enu_m) const;
  /** Pose measurement in the map frame -> internal NED form (covariance rotated too). */
  Measurement poseMeasurementFromMap(const InsState& state, const Eigen::Vector3d& position_enu_m,
                                     const Eigen::Quaterniond& q_enu_from_flu,
                                     const Eigen::Matrix<double, 6, 6>& covariance_map) const;

 private:
  GeographicLib::LocalCartesian local_cartesian_;
};

}  // namespace ins_ndt_fdie::ins
