/** @brief Plain-data sensor samples and navigation states shared by every plugin (no ROS). */
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/** Time in seconds (UTC or bag time); never wall-clock inside algorithms. */
using Time = double;

/** One IMU sample in the body frame FLU (x forward, y left, z up), as in ROS messages. */
struct ImuSample {
  Time t = 0.0;
  Eigen::Vector3d specific_force_mps2 = Eigen::Vector3d::Zero();  ///< incl. gravity (+g on z level)
  Eigen::Vector3d angular_rate_radps = Eigen::Vector3d::Zero();
  bool has_orientation = false;                                     ///< AHRS quaternion present
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< body FLU -> ENU
};

/** Receiver fix quality, ordered from worst to best. */
enum class GnssFixStatus : int8_t {
  kNoFix = -1,
  kSingle = 0,
  kSbas = 1,
  kDgnss = 2,
  kRtkFloat = 3,
  kRtkFixed = 4,
};

const char* toString(GnssFixStatus status);

/** A geodetic GNSS position fix with its reported covariance (ENU, m²). */
struct GnssFix {
  Time t = 0.0;
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;  ///< above the WGS84 ellipsoid
  GnssFixStatus status = GnssFixStatus::kNoFix;
  bool covariance_known = false;
  Eigen::Matrix3d covariance_enu_m2 = Eigen::Matrix3d::Identity();
  bool isValid() const { return status != GnssFixStatus::kNoFix; }
};

/** GNSS velocity in the local ENU frame. */
struct GnssVelocity {
  Time t = 0.0;
  Eigen::Vector3d velocity_enu_mps = Eigen::Vector3d::Zero();
  bool covariance_known = false;
  Eigen::Matrix3d covariance_enu_m2ps2 = Eigen::Matrix3d::Identity();
};

/** Vehicle (odometer / CAN) forward speed. */
struct WheelSpeed {
  Time t = 0.0;
  double speed_mps = 0.0;
  double variance_m2ps2 = -1.0;  ///< < 0: unknown
};

/** One LiDAR return in the sensor frame. */
struct LidarPoint {
  float x = 0.f, y = 0.f, z = 0.f;  ///< [m]
  float intensity = 0.f;
  uint16_t ring = 0;
  float time_offset_s = 0.f;  ///< from the scan start
};

/** One LiDAR sweep; `t` is the scan start. */
struct LidarScan {
  Time t = 0.0;
  std::string frame_id;
  bool has_point_time = false;  ///< false: treat the sweep as one instant
  std::vector<LidarPoint> points;
};

/** Estimated state of the vehicle body in the local `map` ENU frame. */
struct NavState {
  Time t = 0.0;
  Eigen::Vector3d position_enu_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_enu_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< body FLU -> ENU
  /** Covariance of [position(3) velocity(3) attitude-error(3)] in ENU; < 0 on the diagonal:
   * unknown. */
  Eigen::Matrix<double, 9, 9> covariance = Eigen::Matrix<double, 9, 9>::Identity() * -1.0;
};

/** A navigation solution: a NavState labelled with the solution it belongs to. */
struct NavSolution {
  std::string solution;  ///< e.g. "gnss_only", "ins_gnss", "rts"
  NavState state;
  bool has_velocity = false;
  bool has_attitude = false;
};

/** The outcome of registering one LiDAR scan against the map (plain data for events/CSV). */
struct ScanMatch {
  Time t = 0.0;                                                   ///< scan start (the pose's time)
  Eigen::Isometry3d body_in_map = Eigen::Isometry3d::Identity();  ///< registered body pose
  Eigen::Isometry3d prior_body_in_map = Eigen::Isometry3d::Identity();
  /** Of the pose as an estimate of the truth, [v w] (translation, small rotation) in map axes
   *  at the body origin: what the FDE compares with the INS/GNSS covariance. */
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  /** The registration's own (Laplace) covariance against the window, same axes: the error of
   *  the scan relative to the window's scans, from which relative motions are weighted. */
  Eigen::Matrix<double, 6, 6> registration_covariance = Eigen::Matrix<double, 6, 6>::Identity();
  /** Which window the scan was registered in: it changes when the matcher restarts its window,
   *  so poses of two scans are relative to one map only when their window_id is equal. */
  int window_id = 0;
  bool matched = false;  ///< registration ran (false for the first scan / empty map)
  bool converged = false;
  std::string reason;  ///< converged | max_iterations | too_few_points | ... | first_scan
  bool used_idm = false;
  std::string selection_reason;
  int cluster_count = 0;
  double along_track_share = 0.0;
  std::string detail;  ///< the reason explained (the matcher's NdtResult::detail)
  double score = 0.0, nvtl = 0.0, overlap_ratio = 0.0;
  double transformation_probability = 0.0;  ///< score / points used (PCL's definition)
  double min_hessian_eigenvalue = 0.0;
  int matched_points = 0;         ///< points near a usable map voxel at the result
  int iterations = 0;             ///< Newton steps, the sparse start's and IDM's levels included
  int subset_iterations = 0;      ///< of them on the sparse start's point subset
  int overlap_iterations = 0;     ///< overlapping-grid polish steps (0: off or not taken)
  int degenerate_directions = 0;  ///< directions the last Newton step left at the guess
  int points_in = 0, points_used = 0;
  /**
   * [ms] wall time of each step of the scan (total_ms: all of them and the bookkeeping).
   * The window update runs in the background while the next scan is prepared:
   * window_update_ms is its time on this scan's path (waiting for the previous scan's update
   * before aligning, and starting this one's).
   */
  double deskew_ms = 0.0, roi_ms = 0.0, voxel_ms = 0.0, selection_ms = 0.0;
  double match_ms = 0.0, window_update_ms = 0.0, total_ms = 0.0;
  /** [ms] process CPU time during the step (all threads: with a background window update
   *  still running, part of the previous scan's update). */
  double total_cpu_ms = 0.0;
  /** The mapping FDI's branch per channel for the pose the scan entered the window at:
   *  kept | prior | average | none (no FDI in the pipeline). */
  std::string fdi_height_branch = "none";
  std::string fdi_roll_branch = "none";
};

/** Integrity of one output epoch of a solution (plain data; msg/IntegrityStatus's content). */
struct IntegrityStatus {
  Time t = 0.0;
  std::string solution;  ///< the solution the levels bound
  /** false: no usable covariance (the levels are meaningless) or, from the integrity
   *  monitor, a lateral, longitudinal or vertical level above its alert limit or a failed
   *  solution-separation test. */
  bool available = false;
  std::string reason;  ///< ok | no_solution | position_covariance_<problem> | ...
  double horizontal_protection_level_m = 0.0;
  double vertical_protection_level_m = 0.0;
  double lateral_protection_level_m = 0.0;       ///< across the vehicle's heading (0: not computed)
  double longitudinal_protection_level_m = 0.0;  ///< along the vehicle's heading (0: not computed)
  double horizontal_alert_limit_m = 0.0;
  double vertical_alert_limit_m = 0.0;
  double lateral_alert_limit_m = 0.0;
  double longitudinal_alert_limit_m = 0.0;
  bool horizontal_alert = true;               ///< HPL > HAL (or unavailable)
  bool vertical_alert = true;                 ///< VPL > VAL (or unavailable)
  double heading_protection_level_deg = 0.0;  ///< (0: not computed)
  double heading_alert_limit_deg = 0.0;
  /** A solution-separation test failed: a sub-filter without one measurement class disagrees
   *  with the solution beyond its threshold (both alerts are raised). */
  bool fault_detected = false;
  std::string detected_by;  ///< the sub-filter whose test failed ("" = none)
  /** Exclusions and lock-outs since the previous epoch, ';'-separated (e.g. fde_excluded_ndt:
   *  mahalanobis_test_failed), so one stream carries levels, alerts and the FDE's actions. */
  std::string events;
  bool alert() const { return horizontal_alert || vertical_alert; }
};

/** One scan's FDE decision (plain data; msg/FdieDecision's content). */
struct FdieDecision {
  Time t = 0.0;
  std::string solution;    ///< the solution the decision was published as (e.g. ndt_fde)
  std::string choice;      ///< ins_gnss | ins_gnss_lidar | none
  std::string reason;      ///< why (e.g. ndt_consistent, mahalanobis_test_failed, ndt_unhealthy)
  std::string detail;      ///< the numbers behind the reason
  std::string ndt_health;  ///< ok | not_converged:<reason> | low_nvtl | ...
  bool test_performed = false;
  double test_statistic = 0.0;  ///< D^2 of the consistency test
  double test_threshold = 0.0;
  int test_dof = 0;
  std::string fdi_height_branch = "none";  ///< the mapping FDI's branch (see ScanMatch)
  std::string fdi_roll_branch = "none";
  bool fed_back = false;  ///< the registration was published for the filter to fuse
};

}  // namespace ins_ndt_fdie
