/** @brief The rawlog reader's conversions (rawlog_conversions.h). */
#include "rawlog_conversions.h"

#include <cmath>

namespace ins_ndt_fdie::rawlog_conversions {
namespace {

constexpr double kKnotsToMps = 1852.0 / 3600.0;
constexpr double kDegToRad = M_PI / 180.0;

}  // namespace

/**
 * NMEA GGA fix quality -> status. 3 (PPS, the military service) counts as single; 6 (dead
 * reckoning), 7 (manual input), 8 (simulator) and unknown codes are no GNSS fix; 9 (SBAS, an
 * NMEA 2.3 extension of several receivers) is SBAS.
 */
GnssFixStatus statusOfGgaQuality(uint8_t quality) {
  switch (quality) {
    case 1:
      return GnssFixStatus::kSingle;
    case 2:
      return GnssFixStatus::kDgnss;
    case 3:
      return GnssFixStatus::kSingle;
    case 4:
      return GnssFixStatus::kRtkFixed;
    case 5:
      return GnssFixStatus::kRtkFloat;
    case 9:
      return GnssFixStatus::kSbas;
    default:
      return GnssFixStatus::kNoFix;
  }
}

/**
 * Horizontal 1-sigma error per unit of HDOP [m] for a GGA quality: the defaults (epe_quality*)
 * of the usual ROS nmea_navsat_driver, so rawlogs get the covariance that bags recorded through
 * that driver carry. PPS (3) takes the single-point value. 0: no covariance for this quality.
 */
double errorPerHdopM(uint8_t quality) {
  switch (quality) {
    case 1:
      return 4.0;
    case 2:
      return 0.1;
    case 3:
      return 4.0;
    case 4:
      return 0.02;
    case 5:
      return 4.0;
    case 9:
      return 3.0;
    default:
      return 0.0;
  }
}

GnssFix fixFromGga(const GgaFields& gga, Time t) {
  GnssFix fix;
  fix.t = t;
  fix.latitude_deg = gga.latitude_degrees;
  fix.longitude_deg = gga.longitude_degrees;
  // GGA altitude is above the geoid; plus the undulation it is above the ellipsoid. Receivers
  // (and old rawlogs) that leave the undulation empty give 0 here: then this is orthometric.
  fix.height_m = gga.altitude_meters + gga.geoidal_distance;
  fix.status = statusOfGgaQuality(gga.fix_quality);
  // Old rawlogs (MRPT's test_rtk_path) carry the HDOP with thereis_HDOP unset, so a plausible
  // value is used whatever the flag says; 0 and NMEA's 99.9 both mean "unknown".
  const double hdop = gga.HDOP;
  const double error_per_hdop_m = errorPerHdopM(gga.fix_quality);
  if (std::isfinite(hdop) && hdop > 0.0 && hdop < 99.0 && error_per_hdop_m > 0.0) {
    const double sigma_horizontal_m = hdop * error_per_hdop_m;
    const double sigma_vertical_m = 4.0 * sigma_horizontal_m;  // the driver: 2 x (2 x epe)
    fix.covariance_known = true;
    fix.covariance_enu_m2 = Eigen::Vector3d(sigma_horizontal_m * sigma_horizontal_m,
                                            sigma_horizontal_m * sigma_horizontal_m,
                                            sigma_vertical_m * sigma_vertical_m)
                                .asDiagonal();
  }
  return fix;
}

GnssVelocity velocityFromRmc(const RmcFields& rmc, Time t) {
  GnssVelocity velocity;
  velocity.t = t;
  const double speed_mps = rmc.speed_knots * kKnotsToMps;
  const double course_rad = rmc.direction_degrees * kDegToRad;
  velocity.velocity_enu_mps =
      Eigen::Vector3d(speed_mps * std::sin(course_rad), speed_mps * std::cos(course_rad), 0.0);
  velocity.covariance_known = false;
  return velocity;
}

bool hasAccelerationAndRate(const mrpt::obs::CObservationIMU& imu) {
  using namespace mrpt::obs;
  for (auto index : {IMU_X_ACC, IMU_Y_ACC, IMU_Z_ACC, IMU_WX, IMU_WY, IMU_WZ}) {
    if (!imu.has(index)) return false;
  }
  return true;
}

/**
 * MRPT's IMU fields are accelerometer (specific force, +g up when level) and gyro readings in
 * the IMU's own axes; sensorPose is the IMU on the vehicle, whose MRPT axes are x forward,
 * y left, z up (yaw = IMU_WZ about +z). Rotating by it gives body FLU, as MOLA does. The lever
 * arm is not applied. The quaternion fields are not used: MRPT does not define their
 * navigation frame (Xsens firmwares differ: ENU or NWU).
 */
ImuSample imuSampleOf(const mrpt::obs::CObservationIMU& imu, Time t) {
  using namespace mrpt::obs;
  const Eigen::Matrix3d imu_to_body = imu.sensorPose.getRotationMatrix().asEigen();
  const auto& raw = imu.rawMeasurements;
  ImuSample sample;
  sample.t = t;
  sample.specific_force_mps2 =
      imu_to_body * Eigen::Vector3d(raw[IMU_X_ACC], raw[IMU_Y_ACC], raw[IMU_Z_ACC]);
  sample.angular_rate_radps = imu_to_body * Eigen::Vector3d(raw[IMU_WX], raw[IMU_WY], raw[IMU_WZ]);
  return sample;
}

}  // namespace ins_ndt_fdie::rawlog_conversions
