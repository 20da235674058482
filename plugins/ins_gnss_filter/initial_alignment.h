/** @brief Initial alignment: leveling, heading from GNSS course, initial covariance. */
#pragma once

#include "ins_gnss_params.h"
#include "ins_state.h"
#include "measurement_models.h"

#include <optional>

namespace ins_ndt_fdie::ins {

struct RollPitch {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
};

/** Leveling from the mean specific force of a static window (body FRD, f = -g when still). */
RollPitch levelingFromSpecificForce(const Eigen::Vector3d& mean_specific_force_frd_mps2);

/** C_nb = Rz(heading) Ry(pitch) Rx(roll) (FRD relative to NED). */
Eigen::Quaterniond quaternionFromEulerNed(double roll_rad, double pitch_rad, double heading_rad);

/**
 * IMU attitude whose vehicle forward axis (boresight `c_vehicle_from_imu`) points along the
 * GNSS course, with the given IMU roll and pitch.
 */
Eigen::Quaterniond attitudeFromCourse(const RollPitch& level, double course_rad,
                                      const Eigen::Matrix3d& c_vehicle_from_imu);

/** Initial sigmas of the alignment, NED. */
struct InitialUncertainty {
  Eigen::Matrix3d position_covariance_ned_m2 = Eigen::Matrix3d::Identity() * 25.0;
  Eigen::Matrix3d velocity_covariance_ned_m2ps2 = Eigen::Matrix3d::Identity() * 0.25;
  double roll_pitch_sigma_rad = 0.035;
  double heading_sigma_rad = 0.087;
};

/** P0: the given navigation blocks and the grade's turn-on + in-run sensor-error sigmas. */
CovarianceMatrix initialCovariance(const InsGnssParams& params, const InitialUncertainty& u);

}  // namespace ins_ndt_fdie::ins
