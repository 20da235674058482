/** @brief P2D-NDT registration (Magnusson 2009, ch. 6): Newton + Moré–Thuente, multi-threaded. */
#pragma once

#include "chunk_pool.h"
#include "more_thuente.h"
#include "ndt_voxel_map.h"
#include "p2d_ndt_detail.h"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct P2dNdtParams {
  double outlier_ratio = 0.55;               ///< uniform share of the score mixture (thesis, PCL)
  std::string neighbour_search = "direct7";  ///< direct1 | direct7 | direct27 voxels per point
  int max_iterations = 30;  ///< Newton steps on each point set (the sparse start's, the full)
  /** Converged when the Newton step is below both (after the line search it is not clipped). */
  double translation_epsilon_m = 1e-3;  ///< [m]
  double rotation_epsilon_rad = 1e-4;   ///< [rad] (0.006 deg)
  double max_step_translation_m = 1.0;  ///< [m] a longer Newton step is scaled down
  double max_step_rotation_rad = 0.2;   ///< [rad]
  int max_line_search_evaluations = 8;
  /** Threads summing the points (the caller and num_threads - 1 helpers, ChunkPool): 2 uses
   *  both cores of the target machine; a busy machine makes it no slower than 1. */
  int num_threads = 2;
  int min_valid_points = 50;       ///< fewer finite source points: too_few_points
  double min_overlap_ratio = 0.3;  ///< share of points near a usable voxel, else no_correspondences
  double max_correction_m = 5.0;   ///< [m] farther from the initial guess: diverged
  double max_correction_rad = 0.6;  ///< [rad] (34 deg)
  double covariance_scale = 1.0;    ///< extra inflation of the Laplace covariance (see NdtResult)
  /**
   * A converged result with a lower NVTL is low_score: wrong local optima fit much worse.
   * Outdoor pair, 1 m, direct7: right 1.06, wrong optima <= 0.49. NVTL scales with |d1|
   * (resolution), so IDM-NDT applies it at the finest level only. 0 disables.
   */
  double min_nvtl = 0.7;
  /**
   * full: the exact Hessian of eq. 18 (Magnusson 2009). gauss_newton: its IRLS part
   * sum w J^T C J only, positive definite by construction (far from the optimum the exact one
   * is indefinite: points in the Gaussians' tails), so no step overshoots; but it converges
   * only linearly and creeps on sparse scenes (the unit-test yard from 0.4 m off does not
   * converge in 30 steps). Both have the same optimum: the gradient is exact.
   */
  std::string hessian = "full";
  /**
   * Newton does not step along directions whose curvature (rotations scaled by the scan's RMS
   * range) is below this fraction of the largest: they keep the initial guess (the prior)
   * instead of creeping along them to max_iterations. On the simulated drive unobserved
   * directions sit at 1e-5..5e-5 of the largest, observed ones above 1e-2; 1e-3 froze a
   * direction on the way into the basin of the unit-test yard (converged 12 cm off), 1e-4 did
   * not. 0: step along every direction (Magnusson's Newton).
   */
  double degenerate_curvature_ratio = 1e-4;
  /**
   * Sparse start: Newton first runs on every subset_stride-th source point (in voxel order,
   * so about the same share of each voxel) until its step is below subset_epsilon_scale times
   * the epsilons, then on every point from there. The first steps, which cross most of the
   * distance from the guess, cost 1/stride as much; the result is the full source's optimum.
   * If the sparse run ends any other way, or every point observes some direction weakly at
   * its result (scaled curvature below subset_min_curvature_ratio of the largest, as in
   * degenerate_curvature_ratio), the full run starts from the guess. 1: off; sources with
   * fewer than subset_min_points points in the subset start full.
   */
  int subset_stride = 4;
  double subset_epsilon_scale = 10.0;
  int subset_min_points = 400;
  double subset_min_curvature_ratio = 1e-2;

  template <class V>
  void visit(V& v) {
    v.number("outlier_ratio", outlier_ratio, 0.01, 0.99);
    v.choice("neighbour_search", neighbour_search, {"direct1", "direct7", "direct27"});
    v.integer("max_iterations", max_iterations, 1, 1000);
    v.number("translation_epsilon_m", translation_epsilon_m, 1e-7, 1.0);
    v.number("rotation_epsilon_rad", rotation_epsilon_rad, 1e-8, 0.1);
    v.number("max_step_translation_m", max_step_translation_m, 0.01, 100.0);
    v.number("max_step_rotation_rad", max_step_rotation_rad, 0.001, 3.0);
    v.integer("max_line_search_evaluations", max_line_search_evaluations, 1, 100);
    v.integer("num_threads", num_threads, 1, 64);
    v.integer("min_valid_points", min_valid_points, 6, 1000000);
    v.number("min_overlap_ratio", min_overlap_ratio, 0.0, 1.0);
    v.number("max_correction_m", max_correction_m, 0.0, 1000.0);
    v.number("max_correction_rad", max_correction_rad, 0.0, 3.2);
    v.number("covariance_scale", covariance_scale, 1e-6, 1e6);
    v.number("min_nvtl", min_nvtl, 0.0, 100.0);
    v.choice("hessian", hessian, {"full", "gauss_newton"});
    v.number("degenerate_curvature_ratio", degenerate_curvature_ratio, 0.0, 0.5);
    v.integer("subset_stride", subset_stride, 1, 64);
    v.number("subset_epsilon_scale", subset_epsilon_scale, 1.0, 1e4);
    v.integer("subset_min_points", subset_min_points, 6, 1000000);
    v.number("subset_min_curvature_ratio", subset_min_curvature_ratio, 0.0, 1.0);
  }
};

/** d1, d2 of the Gaussian + uniform score mixture (Magnusson 2009, eq. 6.8; PCL's gauss_d1/2). */
struct NdtScoreConstants {
  double d1 = 0.0;  ///< < 0
  double d2 = 0.0;  ///< > 0
  static NdtScoreConstants make(double outlier_ratio, double resolution_m);
};

/** One coarse-to-fine level of a registration (pure NDT has one). */
struct NdtLevelSummary {
  double resolution_m = 0.0;
  int iterations = 0;
  std::string reason;
};

/**
 * The pose parameterisation everywhere (steps, gradient, Hessian, covariance) is a left
 * increment about the sensor origin c, in map axes: delta = [v (m), w (rad)] moves a point
 * y -> exp([w]x)(y - c) + c + v. So v is the sensor's translation and w a small rotation in
 * the map frame, the attitude-error convention of INS filters; unlike eq. 17's Euler angles it
 * has no singularity and, rotating about c instead of the map origin, it does not couple
 * rotation with km-scale translations. The reported pose is a plain Isometry3d.
 */
struct NdtResult {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< source (sensor) -> map
  /**
   * Laplace approximation at the optimum: covariance = covariance_scale * |d1| d2 * H^-1 with
   * H the Hessian of -score. Near a voxel mean -score = const + |d1| d2 / 2 * mahalanobis^2,
   * so |d1| d2 H^-1 is the covariance the same points would give under a Gaussian likelihood.
   * Points are treated as independent: expect it optimistic; covariance_scale inflates it.
   */
  Matrix6d covariance = Matrix6d::Identity();
  Vector6d hessian_eigenvalues = Vector6d::Zero();  ///< of H, ascending; small: degenerate
  double score = 0.0;  ///< eq. 18 with the mixture constants: sum of -d1 exp(-d2/2 m)
  double transformation_probability = 0.0;  ///< score / valid points (PCL's definition)
  /**
   * Nearest-voxel transformation likelihood: mean over matched points of max -d1 exp(...),
   * over the points constrained in 3D when height-only points are given and at least
   * a fifth of the matched points are 3D (a height-only point's 1D residual fits
   * about as well in a wrong optimum: on the outdoor pair they raised wrong optima from
   * <= 0.49 to 0.71-0.76, above min_nvtl), else over all matched points.
   */
  double nvtl = 0.0;
  double overlap_ratio = 0.0;  ///< matched (near a usable voxel) / valid points
  int valid_points = 0;
  int matched_points = 0;
  int iterations = 0;  ///< Newton steps taken (all levels for IDM-NDT), sparse start included
  /** Of `iterations`, the steps on the sparse start's point subset (P2dNdtParams::subset_*). */
  int subset_iterations = 0;
  /** Newton steps of the overlapping-grid polish (SlidingWindowNdtParams::overlapping_grids;
   *  0: off, or the single-grid pose kept). */
  int overlap_iterations = 0;
  /** Directions the last Newton step left at the guess (see degenerate_curvature_ratio). */
  int degenerate_directions = 0;
  /** Unobserved directions at the result set from align's unobserved_from pose (0: none). */
  int unobserved_directions = 0;
  bool converged = false;
  /** converged | max_iterations | too_few_points | no_correspondences | diverged |
   *  not_positive_definite | low_score */
  std::string reason = "not_run";
  std::string detail;  ///< human-readable explanation of the reason
  double time_ms = 0.0;
  std::vector<NdtLevelSummary> levels;
};

/** Score, gradient and Hessian of eq. 18 (of the score itself, not of -score). */
struct NdtDerivatives {
  double score = 0.0;
  Vector6d gradient = Vector6d::Zero();
  Matrix6d hessian = Matrix6d::Zero();
  double best_likelihood_sum = 0.0;  ///< sum over matched points of the max voxel term (NVTL)
  int matched_points = 0;
  /** The same over the matched points constrained in 3D (not height-only). */
  double full_best_likelihood_sum = 0.0;
  int full_matched_points = 0;
};

/** Applies the increment delta = [v, w] about `center` (see NdtResult) to `pose`. */
Eigen::Isometry3d applyIncrement(const Eigen::Isometry3d& pose, const Vector6d& delta,
                                 const Eigen::Vector3d& center);

/**
 * P2D-NDT of a source scan against an NdtVoxelMap (maximises eq. 18 = minimises -score).
 * Each iteration: look up every point's neighbour voxels at the current pose, compute score,
 * gradient and Hessian, take the Newton step (Hessian made positive definite, long steps
 * scaled to max_step_*), and run Moré–Thuente along it with those neighbours kept fixed: the
 * score with fresh look-ups jumps whenever a point crosses a voxel face, which is larger than
 * the decrease of a mm step and would stall any line search.
 * Stops: converged when the Newton step is below both epsilons (so never merely because a
 * step was short), max_iterations, no_correspondences (overlap below min_overlap_ratio),
 * diverged (moved beyond max_correction_*, non-finite, or no descent along a long step),
 * not_positive_definite (final Hessian), low_score (NVTL below min_nvtl).
 * Not thread-safe per instance (scratch buffers); the map is only read. Results do not depend
 * on num_threads: points are summed in fixed chunks whose sums are added in chunk order.
 */
class P2dNdt {
 public:
  explicit P2dNdt(const P2dNdtParams& params = P2dNdtParams());
  const P2dNdtParams& params() const { return params_; }

  /**
   * @param height_only per source point (or empty: none): 1 = the point constrains only its
   * height, through the vertical residual against each voxel's conditional precision C_zz
   * (see addPoint). For ground points: the rings of a multi-beam LiDAR on flat ground form
   * thin lines in the map voxels whose radial narrowness pulls a scan toward the positions
   * of the map's scans; the ground itself only says where "down" is.
   * @param unobserved_from if set, the directions the scene leaves unobserved at the result
   * (degenerate_curvature_ratio) take this pose's value instead of the initial guess's: a
   * registration started from a propagated guess then keeps the prior along them, as one
   * started from the prior does, and only the observed directions come from the scan.
   */
  NdtResult align(const NdtVoxelMap& map, const PointCloudXYZ& source_sensor,
                  const Eigen::Isometry3d& initial_guess,
                  const std::vector<uint8_t>& height_only = {},
                  const Eigen::Isometry3d* unobserved_from = nullptr);

  /** Keeps the finite points of `source_sensor` for the evaluate functions; returns how many. */
  int setSource(const PointCloudXYZ& source_sensor, const std::vector<uint8_t>& height_only = {});
  /** Derivatives at `pose` in the increment chart about `center` (neighbours looked up). */
  NdtDerivatives evaluate(const NdtVoxelMap& map, const Eigen::Isometry3d& pose,
                          const Eigen::Vector3d& center, bool with_hessian) const;
  /** As evaluate(), and keeps each point's neighbour voxels for evaluateWithKeptNeighbours. */
  NdtDerivatives evaluateAndKeepNeighbours(const NdtVoxelMap& map, const Eigen::Isometry3d& pose,
                                           const Eigen::Vector3d& center, bool with_hessian);
  /**
   * Derivatives with the kept neighbour voxels: a smooth function of the pose (no point
   * changes voxels), which the line search needs. The map must not change in between.
   */
  NdtDerivatives evaluateWithKeptNeighbours(const Eigen::Isometry3d& pose,
                                            const Eigen::Vector3d& center, bool with_hessian) const;
  /**
   * The derivatives at `pose` with fresh neighbours, from `with_kept` (this pose's
   * derivatives with the kept neighbours, Hessian included): only the points whose voxel
   * changed are summed again, their old terms taken out and new ones added. Keeps the new
   * neighbours. Equal to evaluateAndKeepNeighbours up to rounding, for a fraction of its cost
   * once the steps are shorter than a voxel.
   */
  NdtDerivatives reassociateKeptNeighbours(const Eigen::Isometry3d& pose,
                                           const Eigen::Vector3d& center,
                                           const NdtDerivatives& with_kept);

 private:
  struct NewtonOutcome;
  NewtonOutcome runNewton(const NdtVoxelMap& map, const Eigen::Isometry3d& guess);
  /** One Newton step with its line search; false (reason set) when the run ends. Converged
   *  below epsilon_scale times the epsilons. */
  bool newtonIteration(const NdtVoxelMap& map, const Eigen::Isometry3d& guess, double epsilon_scale,
                       NewtonOutcome* out);
  /** The sparse start (P2dNdtParams::subset_stride): Newton on the point subset from the
   *  guess; true if it converged (out->pose is then its result). points_ is restored. */
  bool approachOnSubset(const NdtVoxelMap& map, const Eigen::Isometry3d& guess, NewtonOutcome* out);
  /** Moré–Thuente along `step` with the kept neighbours, whose full step is already
   *  evaluated (`at_full_step`); <= 0 if nothing decreases. */
  double searchStepLength(const NewtonOutcome& out, const Vector6d& step,
                          const LineSample& at_full_step) const;
  void finish(const NdtVoxelMap& map, const NewtonOutcome& outcome, NdtResult* result) const;
  /** The Hessian of -score at the result, in the chart about the result's sensor origin. */
  static Matrix6d hessianAboutResult(const NewtonOutcome& outcome);
  /** Moves result->pose along its unobserved directions to `anchor`'s value (see align);
   *  `hessian_f`: hessianAboutResult. */
  void takeUnobservedFrom(const Eigen::Isometry3d& anchor, const Matrix6d& hessian_f,
                          NdtResult* result) const;
  /** Reorders points_ so that points in the same voxel at `pose` are consecutive. */
  void groupSourceByVoxel(const NdtVoxelMap& map, const Eigen::Isometry3d& pose);

  P2dNdtParams params_;
  NeighbourMode mode_;
  std::shared_ptr<ChunkPool> pool_;   // num_threads - 1 helpers (null: one thread); copies share
  PointCloudXYZ points_;              // finite source points
  double rms_range_m_ = 1.0;          // of points_: the rotation scale of the Newton system
  std::vector<uint8_t> height_only_;  // per point of points_ (empty: none)
  PointCloudXYZ grouped_;             // scratch of groupSourceByVoxel and approachOnSubset
  std::vector<uint8_t> grouped_flags_;
  VoxelHashIndex group_index_;
  detail::NdtNeighbourCache cache_;     // reset by align(): the map may have changed
  std::vector<int32_t> list_of_point_;  // per point: its neighbour list at the last look-up
  std::vector<int32_t> previous_list_of_point_;  // scratch of reassociateKeptNeighbours
  NdtScoreConstants kept_constants_;
};

}  // namespace ins_ndt_fdie
