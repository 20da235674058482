/** @brief Voxel-grid downsampling to per-voxel centroids (deterministic order, no PCL). */
#pragma once

#include "voxel_hash.h"

namespace ins_ndt_fdie {

/**
 * Replaces the points of each voxel of `leaf_m` by their centroid. Output order is the order
 * in which voxels are first hit, so the result is reproducible. Non-finite points are dropped.
 * Centroids are summed relative to the voxel corner, so large coordinates lose no precision.
 */
PointCloudXYZ voxelDownsample(const PointCloudXYZ& points, double leaf_m);

}  // namespace ins_ndt_fdie
