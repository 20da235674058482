/** @brief Degenerate translation directions of a registration from the matched surfaces'
 * geometry (their normals), not from the Hessian's scale. */
#pragma once

#include "ndt_voxel_map.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>

namespace ins_ndt_fdie {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

/**
 * The NDT Hessian of a tunnel scan still has a large smallest eigenvalue: a few thousand points
 * each add a little curvature along the tunnel (regularised voxel covariances, a few niches or
 * lamps), so its scale cannot tell "constrained by little" from "constrained". The geometry
 * can: the point-to-plane information of the matched map voxels,
 *   A = 1/N sum_i planarity_i n_i n_i^T   (N matched points, n_i the voxel's normal),
 * is the share of the matched surface facing each direction (trace <= 1; a room gives about
 * 1/3 per axis, a corridor almost 0 along it). Only its horizontal block (map East-North) is
 * judged: the vertical is the ground's, whose share per point says how sparsely the
 * registration samples the ground (source_ground_voxel_leaf_m), not how well it constrains the
 * height (on the simulated loop the vertical share is the smallest at most intersections).
 * A horizontal direction whose share is below min_information_per_point is degenerate: the
 * registration's covariance is inflated along it by degenerate_std_m, so the FDE and the aided
 * filter take the INS there, not the scan.
 */
struct GeometricDegeneracyParams {
  bool enabled = false;  ///< off: the registration covariance is the Hessian's alone
  /** Share of the matched surface (0..1, per matched point, planarity-weighted) that must
   *  face a translation direction for it to count as observed. */
  double min_information_per_point = 0.02;
  /** [m] standard deviation added along each degenerate direction of the registration
   *  covariance (its position block, map axes). */
  double degenerate_std_m = 1.0;
  /** Fewer matched points: the measure is not computed (nothing flagged). */
  int min_matched_points = 50;

  template <class V>
  void visit(V& v) {
    v.boolean("enabled", enabled);
    v.number("min_information_per_point", min_information_per_point, 0.0, 1.0);
    v.number("degenerate_std_m", degenerate_std_m, 0.0, 1e4);
    v.integer("min_matched_points", min_matched_points, 1, 1000000);
  }
};

/** The horizontal translation information of one registration's matched surfaces. */
struct GeometricDegeneracy {
  bool computed = false;  ///< false: fewer than min_matched_points matched
  int matched_points = 0;
  /** Eigenvalues (ascending) of A's East-North block and its eigenvectors (columns: unit
   *  horizontal vectors in map axes, the same directions in vehicle axes). */
  Eigen::Vector2d information_per_point = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 3, 2> directions_map = Eigen::Matrix<double, 3, 2>::Identity();
  Eigen::Matrix<double, 3, 2> directions_vehicle = Eigen::Matrix<double, 3, 2>::Identity();
  double vertical_information_per_point = 0.0;  ///< A's up-up element (reported, not judged)
  int degenerate_directions = 0;                ///< the first this many columns are degenerate
};

/**
 * Planarity (lambda2 - lambda1) / lambda3 of a voxel's covariance (ascending eigenvalues) and
 * its normal (the eigenvector of lambda1), from its inverse covariance. A plane gives about 1,
 * a line or a blob about 0.
 */
double voxelPlanarity(const Eigen::Matrix3d& inverse_covariance, Eigen::Vector3d* normal);

/**
 * A of the points `points_sensor` at `sensor_in_map` against the usable voxels of `map` (each
 * point's own voxel), eigen-decomposed; `vehicle_in_map` rotates the directions into the
 * vehicle frame. Horizontal directions with information below params.min_information_per_point
 * are degenerate.
 */
GeometricDegeneracy geometricDegeneracy(const NdtVoxelMap& map, const PointCloudXYZ& points_sensor,
                                        const Eigen::Isometry3d& sensor_in_map,
                                        const Eigen::Matrix3d& vehicle_in_map,
                                        const GeometricDegeneracyParams& params);

/** `covariance` ([v w], map axes) plus degenerate_std_m^2 d d^T on its position block for
 *  every degenerate direction d. */
Matrix6d inflatedAlongDegenerateDirections(const Matrix6d& covariance,
                                           const GeometricDegeneracy& degeneracy,
                                           double degenerate_std_m);

/** "geometry: info 0.0040 0.3100 up 0.5200 per point, weakest (0.99 0.05 0.00) vehicle, 1
 *  degenerate" */
std::string describe(const GeometricDegeneracy& degeneracy);

}  // namespace ins_ndt_fdie
