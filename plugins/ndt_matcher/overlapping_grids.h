/** @brief Overlapping NDT grids (Biber & Strasser 2003; Magnusson 2009 §6.2): the score summed
 * over copies of the map shifted by half a voxel, and a Newton polish of a converged pose on it. */
#pragma once

#include "ndt_voxel_map.h"
#include "p2d_ndt.h"

#include <vector>

namespace ins_ndt_fdie {

/**
 * The shifts of `grids` overlapping grids of edge `resolution_m`, the unshifted grid first:
 * 1: none; 2: + the body diagonal (r/2, r/2, r/2); 4: + the three face diagonals
 * (r/2, r/2, 0), (r/2, 0, r/2), (0, r/2, r/2) (every axis is shifted in half of the grids);
 * 8: every corner of {0, r/2}^3. Other counts: empty.
 */
std::vector<Eigen::Vector3d> overlappingGridShifts(int grids, double resolution_m);

/** One grid: a map built from the map points translated by shift_m (map frame + shift). */
struct ShiftedGrid {
  const NdtVoxelMap* map = nullptr;
  Eigen::Vector3d shift_m = Eigen::Vector3d::Zero();
};

/**
 * Sum of P2dNdt::evaluate over the grids (the points of `ndt`'s last setSource/align).
 * A grid shifted by s sees the pose T as Translation(s) T and the chart centre as c + s: the
 * increment chart is the same, so gradients and Hessians add.
 */
NdtDerivatives evaluateOverlappingGrids(const P2dNdt& ndt, const std::vector<ShiftedGrid>& grids,
                                        const Eigen::Isometry3d& pose,
                                        const Eigen::Vector3d& center, bool with_hessian);

struct OverlapPolishParams {
  /** From a single-grid optimum one Newton step gets there: on the real outdoor pair further
   *  steps moved the pose < 0.3 mm and < 0.002 deg, at the cost of a full evaluation each. */
  int max_iterations = 1;
  int max_halvings = 6;                 ///< backtracking: a step is halved at most this often
  double translation_epsilon_m = 1e-4;  ///< [m] converged when the step is below both
  double rotation_epsilon_rad = 1e-5;   ///< [rad]
  double max_correction_m = 0.25;       ///< [m] farther from the start: the start is kept
  double max_correction_rad = 0.01;     ///< [rad] (0.6 deg)
};

/**
 * Newton steps on the summed score from `start` (a converged single-grid result of `ndt` on
 * grids[0].map, whose source points `ndt` still holds), each with a backtracking line search
 * (fresh voxel look-ups: the sum over overlapping grids has far smaller jumps than one grid).
 * Directions below ndt's degenerate_curvature_ratio (rotations scaled by `length_m`, the
 * source's RMS range) are not stepped, as in P2dNdt. Only the pose changes, and only if the
 * summed score rose and the pose stayed within max_correction_* of the start; the health
 * fields stay those of the single-grid optimum. @return Newton steps taken (0: start kept).
 */
int polishOnOverlappingGrids(const P2dNdt& ndt, const std::vector<ShiftedGrid>& grids,
                             double length_m, const OverlapPolishParams& params, NdtResult* result);

}  // namespace ins_ndt_fdie
