/**
 * @brief Plugin types <-> ROS messages, in one place (each direction round-trip tested).
 * Frames follow REP-103/105: poses in the `map` frame (ENU), bodies FLU; covariances of
 * geometry_msgs are [x y z rot_x rot_y rot_z], row major.
 */
#pragma once

#include "messages.h"

#include <ins_ndt_fdie/geodesy.h>
#include <ins_ndt_fdie/plugin_base.h>
#include <ins_ndt_fdie/types.h>

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/NavSatFix.h>

#include <string>

namespace ins_ndt_fdie::ros_conversions {

/** The frames the messages are expressed in. */
struct Frames {
  std::string map = "map";
  std::string body = "base_link";
};

ros::Time toRosTime(Time t);

// Navigation states -------------------------------------------------------------------------
ins_ndt_fdie_msgs::NavState toRos(
    const NavState& s, const std::string& source, const Frames& frames,
    uint8_t status = ins_ndt_fdie_msgs::NavState::STATUS_VELOCITY_AND_ATTITUDE);
NavState fromRos(const ins_ndt_fdie_msgs::NavState& m);

/**
 * A solution as nav_msgs/Odometry: pose in frames.map, twist in the body frame (REP-105: the
 * twist is in child_frame_id), covariances from the state's; unknown parts get -1 diagonals.
 */
nav_msgs::Odometry toOdometry(const NavSolution& s, const Frames& frames);
/** The inverse (has_velocity/has_attitude from the covariances' known marks). */
NavSolution fromOdometry(const nav_msgs::Odometry& m, const std::string& solution);

/** The solution as a geodetic fix through the datum (status FIX, covariance ENU). */
sensor_msgs::NavSatFix toNavSatFix(const NavSolution& s, const Datum& datum, const Frames& frames);
/** The datum as a latched NavSatFix (stamp 0, covariance unknown). */
sensor_msgs::NavSatFix datumToNavSatFix(const Geodetic& origin, const std::string& map_frame);

/** The body pose in the map as a tf transform (map -> body). */
geometry_msgs::TransformStamped toTransform(const NavState& s, const Frames& frames);

// Scan registration -------------------------------------------------------------------------
ins_ndt_fdie_msgs::ScanMatch toRos(const ScanMatch& m, const std::string& source,
                                   const Frames& frames);
ScanMatch fromRos(const ins_ndt_fdie_msgs::ScanMatch& m);

// FDIE ---------------------------------------------------------------------------------------
ins_ndt_fdie_msgs::IntegrityStatus toRos(const IntegrityStatus& s, const Frames& frames);
IntegrityStatus fromRos(const ins_ndt_fdie_msgs::IntegrityStatus& m);
ins_ndt_fdie_msgs::FdieDecision toRos(const FdieDecision& d, const Frames& frames);
FdieDecision fromRos(const ins_ndt_fdie_msgs::FdieDecision& m);

// Health -------------------------------------------------------------------------------------
/** name: the plugin instance; hardware_id: the host's name. */
diagnostic_msgs::DiagnosticStatus toRos(const HealthReport& h, const std::string& name,
                                        const std::string& hardware_id);
HealthReport fromRos(const diagnostic_msgs::DiagnosticStatus& m);

}  // namespace ins_ndt_fdie::ros_conversions
