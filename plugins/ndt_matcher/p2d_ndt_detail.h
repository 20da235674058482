/** @brief Internals of P2dNdt shared by its source files: the neighbour cache, the scaled
 * curvature. */
#pragma once

#include "ndt_voxel_map.h"
#include "voxel_hash.h"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <cstdint>
#include <vector>

namespace ins_ndt_fdie {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

namespace detail {

/**
 * The neighbour voxels of every voxel key looked up during one alignment.
 * Points move little between Newton iterations, so most keys repeat: one probe of this small
 * table instead of 1/7/27 probes of the map's. Valid while the map is unchanged (version).
 */
struct NdtNeighbourCache {
  const NdtVoxelMap* map = nullptr;
  uint64_t map_version = 0;
  NeighbourMode mode = NeighbourMode::kDirect7;
  VoxelHashIndex index;                      ///< voxel key -> list
  std::vector<const VoxelGaussian*> voxels;  ///< lists back to back
  std::vector<int32_t> list_begin{0};        ///< list l is voxels[list_begin[l], list_begin[l+1])

  void reset(const NdtVoxelMap* for_map, NeighbourMode for_mode);
  bool isFor(const NdtVoxelMap& m, NeighbourMode for_mode) const;
  /** The list of each point at `pose` (-1: outside the key range or no usable neighbour). */
  void lookUp(const PointCloudXYZ& points, const Eigen::Isometry3d& pose,
              std::vector<int32_t>* list_of_point);
};

/**
 * The Hessian of -score with rotations scaled by `length_m` (the scan's RMS range), D H D with
 * D = diag(1, 1, 1, 1/L, 1/L, 1/L): radians times L are metres at the points, so curvatures
 * compare across translation and rotation. Newton's step, its degenerate-direction test and
 * the sparse start's weak-direction test all read this decomposition.
 */
struct ScaledCurvature {
  ScaledCurvature(const Matrix6d& hessian_f, double length_m);
  Vector6d scale;                                  ///< D's diagonal: delta = D delta_scaled
  Eigen::SelfAdjointEigenSolver<Matrix6d> solver;  ///< of D H D
  Vector6d curvature;                              ///< |eigenvalues|, in the solver's order
  double largest = 0.0;                            ///< max of curvature
};

}  // namespace detail
}  // namespace ins_ndt_fdie
