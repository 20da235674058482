/** @brief Overlapping grids: shifts, the summed score's derivatives, the Newton polish. */
// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's 6x6 SelfAdjointEigenSolver.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "overlapping_grids.h"
#include "p2d_ndt_detail.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie {

using detail::ScaledCurvature;
namespace {

/** Newton step for f = -score as in P2dNdt (|eigenvalues|, rotations scaled by length_m). */
bool polishStep(const Matrix6d& hessian_f, const Vector6d& gradient_f, double length_m,
                double degenerate_ratio, Vector6d* step) {
  const ScaledCurvature scaled(hessian_f, length_m);
  const Vector6d& scale = scaled.scale;
  const Vector6d& curvature = scaled.curvature;
  const double largest = scaled.largest;
  if (!(largest > 0.0) || !std::isfinite(largest)) return false;
  Vector6d inverse = Vector6d::Zero();
  for (int i = 0; i < 6; ++i) {
    if (curvature(i) >= std::max(degenerate_ratio, 1e-6) * largest) inverse(i) = 1.0 / curvature(i);
  }
  const Matrix6d& v = scaled.solver.eigenvectors();
  const Vector6d scaled_step =
      -(v * inverse.asDiagonal() * v.transpose()) * (scale.asDiagonal() * gradient_f);
  *step = scale.asDiagonal() * scaled_step;
  return step->allFinite();
}

}  // namespace

std::vector<Eigen::Vector3d> overlappingGridShifts(int grids, double resolution_m) {
  const double h = 0.5 * resolution_m;
  switch (grids) {
    case 1:
      return {Eigen::Vector3d::Zero()};
    case 2:
      return {Eigen::Vector3d::Zero(), Eigen::Vector3d(h, h, h)};
    case 4:
      return {Eigen::Vector3d::Zero(), Eigen::Vector3d(h, h, 0.0), Eigen::Vector3d(h, 0.0, h),
              Eigen::Vector3d(0.0, h, h)};
    case 8: {
      std::vector<Eigen::Vector3d> shifts;
      for (int corner = 0; corner < 8; ++corner) {
        shifts.emplace_back((corner & 1) * h, ((corner >> 1) & 1) * h, ((corner >> 2) & 1) * h);
      }
      return shifts;
    }
    default:
      return {};
  }
}

NdtDerivatives evaluateOverlappingGrids(const P2dNdt& ndt, const std::vector<ShiftedGrid>& grids,
                                        const Eigen::Isometry3d& pose,
                                        const Eigen::Vector3d& center, bool with_hessian) {
  NdtDerivatives total;
  for (const ShiftedGrid& grid : grids) {
    Eigen::Isometry3d shifted = pose;
    shifted.translation() += grid.shift_m;
    const NdtDerivatives d = ndt.evaluate(*grid.map, shifted, center + grid.shift_m, with_hessian);
    total.score += d.score;
    total.gradient += d.gradient;
    if (with_hessian) total.hessian += d.hessian;
    total.best_likelihood_sum += d.best_likelihood_sum;
    total.matched_points += d.matched_points;
    total.full_best_likelihood_sum += d.full_best_likelihood_sum;
    total.full_matched_points += d.full_matched_points;
  }
  return total;
}

int polishOnOverlappingGrids(const P2dNdt& ndt, const std::vector<ShiftedGrid>& grids,
                             double length_m, const OverlapPolishParams& params,
                             NdtResult* result) {
  if (grids.size() < 2 || !result->converged) return 0;
  const Eigen::Isometry3d start = result->pose;
  const Eigen::Vector3d center = start.translation();
  Eigen::Isometry3d pose = start;
  NdtDerivatives at_pose = evaluateOverlappingGrids(ndt, grids, pose, center, true);
  const double start_score = at_pose.score;
  int iterations = 0;
  while (iterations < params.max_iterations) {
    if (iterations > 0) at_pose = evaluateOverlappingGrids(ndt, grids, pose, center, true);
    Vector6d step;
    if (!polishStep(-at_pose.hessian, -at_pose.gradient, length_m,
                    ndt.params().degenerate_curvature_ratio, &step)) {
      break;
    }
    if (step.head<3>().norm() < params.translation_epsilon_m &&
        step.tail<3>().norm() < params.rotation_epsilon_rad) {
      break;
    }
    bool improved = false;
    for (int halving = 0; halving <= params.max_halvings && !improved; ++halving) {
      const Eigen::Isometry3d trial = applyIncrement(pose, step, center);
      const NdtDerivatives at_trial = evaluateOverlappingGrids(ndt, grids, trial, center, false);
      if (at_trial.score > at_pose.score) {
        pose = trial;
        at_pose.score = at_trial.score;  // the Hessian is re-evaluated only if a step follows
        improved = true;
      } else {
        step *= 0.5;
      }
    }
    if (!improved) break;
    ++iterations;
  }
  const double moved_m = (pose.translation() - start.translation()).norm();
  const double turned_rad = Eigen::AngleAxisd(pose.linear() * start.linear().transpose()).angle();
  if (iterations == 0 || !(at_pose.score > start_score) || moved_m > params.max_correction_m ||
      turned_rad > params.max_correction_rad) {
    return 0;
  }
  result->pose = pose;
  result->pose.linear() = Eigen::Quaterniond(pose.linear()).normalized().matrix();
  return iterations;
}

}  // namespace ins_ndt_fdie
