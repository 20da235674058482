/** @brief The paper's NDT selection rule (§2.3.4): ground removal, clusters, along-track share. */
#pragma once

#include "voxel_hash.h"

#include <cstdint>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

struct ScanAnalysisParams {
  double ground_cell_m = 1.0;        ///< [m] xy grid cell of the lowest-point ground test
  double ground_tolerance_m = 0.25;  ///< [m] points this close above their cell's lowest are ground
  /** [m] a cell whose lowest point is higher than this above the scan's ground level (its
   *  10th height percentile) sees no ground (a car roof, a wall top): none of it is ground. */
  double ground_max_step_m = 1.0;
  double cluster_tolerance_m = 1.5;  ///< [m] Euclidean clustering distance (Table 1)
  int cluster_min_points = 30;       ///< smaller clusters are noise (Table 1)
  /** The paper gives no thresholds; these are starting values, to be tuned on the simulator. */
  int pure_ndt_min_clusters = 10;
  double pure_ndt_min_along_track_share = 0.6;

  template <class V>
  void visit(V& v) {
    v.number("ground_cell_m", ground_cell_m, 0.1, 10.0);
    v.number("ground_tolerance_m", ground_tolerance_m, 0.01, 2.0);
    v.number("ground_max_step_m", ground_max_step_m, 0.0, 10.0);
    v.number("cluster_tolerance_m", cluster_tolerance_m, 0.05, 10.0);
    v.integer("cluster_min_points", cluster_min_points, 1, 1000000);
    v.integer("pure_ndt_min_clusters", pure_ndt_min_clusters, 0, 100000);
    v.number("pure_ndt_min_along_track_share", pure_ndt_min_along_track_share, 0.0, 1.0);
  }
};

/** Which registration the selection rule chose for a scan, and why. */
struct ScanAnalysis {
  bool use_idm = false;
  int cluster_count = 0;  ///< clusters with >= cluster_min_points
  double along_track_share =
      0.0;  ///< clustered points with |x| > |y| (|azimuth| < 45 or > 135 deg)
  std::string reason;
  int ground_points = 0;
  int non_ground_points = 0;
  int clustered_points = 0;
  std::vector<int> cluster_sizes;  ///< of the counted clusters, largest first
  std::vector<uint8_t> ground;     ///< per input point: 1 = ground (groundMask)
};

/**
 * Ground mask (1 = ground) by the grid lowest-point test: simple, robust to objects standing on
 * the ground and needing no plane fit; terrain steeper than ground_max_step_m over the scan
 * (hills) is taken as objects. Non-finite points are never ground.
 */
std::vector<uint8_t> groundMask(const PointCloudXYZ& points, const ScanAnalysisParams& params);

/**
 * Euclidean clustering of points[indices] (single linkage at `tolerance_m`): cells of
 * tolerance/sqrt(3) hold points that are all within tolerance of each other, so clustering
 * joins cells (union-find) and compares points only between nearby cells not yet joined.
 * @return a label per entry of `indices` (dense, 0..n-1, in order of first appearance).
 */
std::vector<int> euclideanClusterLabels(const PointCloudXYZ& points,
                                        const std::vector<int>& indices, double tolerance_m);

/**
 * The selection rule on a scan in the vehicle frame (x forward, z up; deskewed, not yet
 * georeferenced): pure NDT if cluster_count >= pure_ndt_min_clusters or along_track_share
 * >= pure_ndt_min_along_track_share, IDM-NDT otherwise. The share is over the clustered
 * points (the paper analyses the distribution "after segmentation"); 0 when there are none.
 */
ScanAnalysis analyzeScan(const PointCloudXYZ& points_vehicle, const ScanAnalysisParams& params);

}  // namespace ins_ndt_fdie
