/**
 * @brief The rawlog reader's conversions of MRPT observations (NMEA GGA/RMC messages, IMU
 * readings) into the package's sensor types.
 */
#pragma once

#include <ins_ndt_fdie/types.h>

#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/obs/CObservationIMU.h>

#include <cstdint>

namespace ins_ndt_fdie::rawlog_conversions {

using GgaFields = mrpt::obs::gnss::Message_NMEA_GGA::content_t;
using RmcFields = mrpt::obs::gnss::Message_NMEA_RMC::content_t;

/** NMEA GGA fix quality -> status (see the definition for the codes). */
GnssFixStatus statusOfGgaQuality(uint8_t quality);
/** Horizontal 1-sigma error per unit of HDOP [m] for a GGA quality; 0: no covariance. */
double errorPerHdopM(uint8_t quality);
/** A GGA message -> fix (ellipsoidal height when the undulation is given; HDOP covariance). */
GnssFix fixFromGga(const GgaFields& gga, Time t);
/** RMC speed over ground and course (clockwise from true north) -> ENU; RMC has no climb. */
GnssVelocity velocityFromRmc(const RmcFields& rmc, Time t);
/** Whether the IMU observation has all three accelerations and rates. */
bool hasAccelerationAndRate(const mrpt::obs::CObservationIMU& imu);
/** The IMU reading rotated into body FLU by its sensorPose (see the definition). */
ImuSample imuSampleOf(const mrpt::obs::CObservationIMU& imu, Time t);

}  // namespace ins_ndt_fdie::rawlog_conversions
