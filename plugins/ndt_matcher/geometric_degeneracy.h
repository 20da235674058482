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
 *   A = sum_i planarity_i n_i n_i^T   (over the matched points, n_i the voxel's normal),
 * whose eigenvalue in a direction is the number of matched points on planes facing it (a plane
 * at an angle counts cos^2). Per point (A / N) it is the share of the matched surface facing
 * the direction (about 1/3 per axis in a room, almost 0 along a corridor); that share alone
 * flags too much: on the simulated loop, scans with 1-2 % of 3000 points facing along track
 * register the along-track motion as well as any (bench/results/geometric_degeneracy_*.md).
 * Only A's horizontal block (map East-North) is judged: its vertical is the ground's, whose
 * share says how sparsely the registration samples the ground (source_ground_voxel_leaf_m),
 * not how well it constrains the height.
 * A horizontal direction faced by fewer than min_facing_points points is degenerate: the
 * registration's covariance is inflated along it by degenerate_std_m, so the FDE and the aided
 * filter take the INS there, not the scan.
 */
struct GeometricDegeneracyParams {
  bool enabled = false;  ///< off: the registration covariance is the Hessian's alone
  /** Matched points (planarity-weighted, cos^2 of their plane's angle) that must face a
   *  horizontal direction for it to count as observed; depends on the source's density
   *  (preprocessing.source_voxel_leaf_m). */
  double min_facing_points = 30.0;
  /** [m] standard deviation added along each degenerate direction of the registration
   *  covariance (its position block, map axes). */
  double degenerate_std_m = 1.0;

  template <class V>
  void visit(V& v) {
    v.boolean("enabled", enabled);
    v.number("min_facing_points", min_facing_points, 0.0, 1e6);
    v.number("degenerate_std_m", degenerate_std_m, 0.0, 1e4);
  }
};

/** The horizontal translation information of one registration's matched surfaces. */
struct GeometricDegeneracy {
  bool computed = false;  ///< false: no point matched (nothing flagged)
  int matched_points = 0;
  /** Eigenvalues (ascending) of A's East-North block, facing points, and its eigenvectors
   *  (columns: unit horizontal vectors in map axes, the same directions in vehicle axes). */
  Eigen::Vector2d facing_points = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 3, 2> directions_map = Eigen::Matrix<double, 3, 2>::Identity();
  Eigen::Matrix<double, 3, 2> directions_vehicle = Eigen::Matrix<double, 3, 2>::Identity();
  double vertical_facing_points = 0.0;  ///< A's up-up element (reported, not judged)
  int degenerate_directions = 0;        ///< the first this many columns are degenerate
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
 * vehicle frame. Horizontal directions faced by fewer than params.min_facing_points are
 * degenerate.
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

/** "geometry: facing 4.1 310.2 up 520.0 of 1000 points, weakest (0.99 0.05 0.00) vehicle, 1
 *  degenerate" */
std::string describe(const GeometricDegeneracy& degeneracy);

}  // namespace ins_ndt_fdie
