/** @brief Scan preprocessing steps (paper §2.3.1): deskew, ROI extraction, voxel filter,
 * georeferencing. */
#pragma once

#include <ins_ndt_fdie/types.h>

#include "voxel_hash.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

struct ScanPreprocessingParams {
  bool deskew = true;
  double min_range_m = 1.5;   ///< closer returns hit the vehicle or its sensors
  double max_range_m = 80.0;  ///< farther returns are sparse and often refracted
  /** The vehicle's own body, as a box in the sensor frame [m]; points inside are removed. */
  std::vector<double> body_box_min_m = {-2.5, -1.1, -2.5};
  std::vector<double> body_box_max_m = {2.5, 1.1, 0.3};
  double min_z_m = -5.0;  ///< [m] height band in the sensor frame
  double max_z_m = 30.0;
  double voxel_leaf_m = 0.3;  ///< [m] 0 = no voxel filter
  /**
   * [m] Registration uses the scan filtered again at this leaf (the map keeps voxel_leaf_m
   * points: more per voxel, better Gaussians); <= voxel_leaf_m: the same points. A sparser
   * source costs less CPU per scan for a slightly larger scan-to-scan error.
   */
  double source_voxel_leaf_m = 0.5;
  /**
   * [m] With ground_height_only, the source's ground points are filtered at this leaf: each
   * constrains only height, roll and pitch, so a sparse set says as much as the dense rings
   * near the sensor. <= the other points' leaf: the same leaf.
   */
  double source_ground_voxel_leaf_m = 1.0;

  template <class V>
  void visit(V& v) {
    v.boolean("deskew", deskew);
    v.number("min_range_m", min_range_m, 0.0, 500.0);
    v.number("max_range_m", max_range_m, 0.1, 500.0);
    v.vector("body_box_min_m", body_box_min_m, 3);
    v.vector("body_box_max_m", body_box_max_m, 3);
    v.number("min_z_m", min_z_m, -1000.0, 1000.0);
    v.number("max_z_m", max_z_m, -1000.0, 1000.0);
    v.number("voxel_leaf_m", voxel_leaf_m, 0.0, 10.0);
    v.number("source_voxel_leaf_m", source_voxel_leaf_m, 0.0, 10.0);
    v.number("source_ground_voxel_leaf_m", source_ground_voxel_leaf_m, 0.0, 10.0);
  }
  /** "" if consistent, else a message naming the keys. */
  std::string check() const;
};

/** Sensor pose in the map at a time, or nothing when unknown. */
using SensorPoseAt = std::function<std::optional<Eigen::Isometry3d>(Time t)>;

struct DeskewOutcome {
  PointCloudXYZ points;   ///< in the sensor frame at `reference_time`
  bool deskewed = false;  ///< false: no per-point time or no motion: points unchanged
  std::string reason;     ///< why not deskewed
};

/**
 * Undistorts a sweep: each point p_i taken at t + dt_i is moved to the sensor frame at the scan
 * start, p = T(t)^-1 T(t + dt_i) p_i. The motion is sampled at `knots` times over the sweep
 * and each point blends the two neighbouring knot transforms (exact to the knot spacing).
 */
DeskewOutcome deskewScan(const LidarScan& scan, const SensorPoseAt& pose_at, int knots = 64);

/** Range band, body box and height band of the params; returns the kept points. */
PointCloudXYZ extractRegionOfInterest(const PointCloudXYZ& points,
                                      const ScanPreprocessingParams& params);

/** Direct georeferencing (eq. 13-14): sensor -> map from body -> map and sensor -> body. */
inline Eigen::Isometry3d sensorInMap(const Eigen::Isometry3d& body_in_map,
                                     const Eigen::Isometry3d& sensor_in_body) {
  return body_in_map * sensor_in_body;  // R_l^m = R_b^m R_l^b, r_l^m = r_b^m + R_b^m r_l^b
}

/** The sensor mounting from a lever arm [m] and boresight roll/pitch/yaw [deg] (R = Rz Ry Rx). */
Eigen::Isometry3d mountingTransform(const std::vector<double>& lever_arm_m,
                                    const std::vector<double>& boresight_rpy_deg);

/** Points of a LidarScan as float xyz (no motion correction). */
PointCloudXYZ scanPoints(const LidarScan& scan);

/** The time of the sweep's last point (its start when the scan has no per-point time). */
Time sweepEnd(const LidarScan& scan);

/** Constant-velocity model from two timed poses, usable as SensorPoseAt. */
SensorPoseAt constantVelocityPoseAt(Time t0, const Eigen::Isometry3d& pose0, Time t1,
                                    const Eigen::Isometry3d& pose1);

}  // namespace ins_ndt_fdie
