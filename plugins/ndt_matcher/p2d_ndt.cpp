/** @brief P2dNdt::align: Newton iterations, Moré–Thuente steps, convergence, health checks. */
// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's 6x6 SelfAdjointEigenSolver;
// it is raised where Eigen/Core is included, so it is silenced for this file.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "p2d_ndt.h"
#include "p2d_ndt_detail.h"

#include "more_thuente.h"

#include <Eigen/Eigenvalues>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace ins_ndt_fdie {

using detail::ScaledCurvature;

struct P2dNdt::NewtonOutcome {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // chart centre: the initial sensor origin
  NdtDerivatives at_pose;                            // with Hessian, chart about `center`
  int iterations = 0;
  int subset_iterations = 0;      // of iterations: on the sparse start's subset
  int degenerate_directions = 0;  // of the last Newton step
  std::string reason, detail;

  static NewtonOutcome startingAt(const Eigen::Isometry3d& guess) {
    NewtonOutcome out;
    out.pose = guess;
    out.center = guess.translation();
    return out;
  }

  /** Ends the run: records why and returns false (for `return out->stop(...)`). */
  bool stop(const char* why, const std::string& explanation) {
    reason = why;
    detail = explanation;
    return false;
  }
};

namespace {

// Curvatures below this fraction of the largest are raised to it: keeps the solve bounded.
constexpr double kMinCurvatureRatio = 1e-6;

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char text[200];
  std::snprintf(text, sizeof(text), fmt, a, b, c);
  return text;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& r) {
  Eigen::Matrix3d k;
  k << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
  return k;
}

/**
 * Newton step -H^-1 g for f = -score with H made positive definite: eigenvalues replaced by
 * max(|lambda|, 1e-6 max|lambda|), so saddle directions are descended, not climbed. Solved
 * with rotations scaled by `length_m` (radians times the scan's RMS range are metres at the
 * points), where curvatures compare across translation and rotation: directions below
 * `degenerate_ratio` of the largest are not stepped at all (the scene does not observe them;
 * Newton would creep along them for tens of iterations). @return those directions' count in
 * `degenerate`, false if the Hessian has no usable curvature.
 */
bool newtonStep(const Matrix6d& hessian_f, const Vector6d& gradient_f, double length_m,
                double degenerate_ratio, Vector6d* step, int* degenerate) {
  const ScaledCurvature scaled(hessian_f, length_m);
  const Vector6d& scale = scaled.scale;
  const Vector6d& curvature = scaled.curvature;
  const double largest = scaled.largest;
  if (!(largest > 0.0) || !std::isfinite(largest)) return false;
  Vector6d inverse = Vector6d::Zero();
  *degenerate = 0;
  for (int i = 0; i < 6; ++i) {
    if (curvature(i) < degenerate_ratio * largest) {
      ++*degenerate;
    } else {
      inverse(i) = 1.0 / std::max(curvature(i), kMinCurvatureRatio * largest);
    }
  }
  const Matrix6d& v = scaled.solver.eigenvectors();
  const Vector6d scaled_step =
      -(v * inverse.asDiagonal() * v.transpose()) * (scale.asDiagonal() * gradient_f);
  *step = scale.asDiagonal() * scaled_step;
  return step->allFinite();
}

/** NdtResult::nvtl from the derivatives at the result. */
double nearestVoxelLikelihood(const NdtDerivatives& d) {
  constexpr double kNvtlMinFullShare = 0.2;
  if (d.full_matched_points > 0 && d.full_matched_points >= kNvtlMinFullShare * d.matched_points)
    return d.full_best_likelihood_sum / d.full_matched_points;
  return d.matched_points > 0 ? d.best_likelihood_sum / d.matched_points : 0.0;
}

/** The smallest over the largest |eigenvalue| of `hessian_f` with rotations scaled by
 *  `length_m`, as newtonStep compares them (0 if the Hessian is zero or not finite). */
double weakestCurvatureRatio(const Matrix6d& hessian_f, double length_m) {
  if (!hessian_f.allFinite()) return 0.0;
  const ScaledCurvature scaled(hessian_f, length_m);
  return scaled.largest > 0.0 ? scaled.curvature.minCoeff() / scaled.largest : 0.0;
}

double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle();
}

}  // namespace

namespace {
Vector6d rotationScale(double length_m) {
  Vector6d scale = Vector6d::Ones();
  scale.tail<3>().setConstant(1.0 / std::max(length_m, 1e-3));
  return scale;
}
}  // namespace

detail::ScaledCurvature::ScaledCurvature(const Matrix6d& hessian_f, double length_m)
    : scale(rotationScale(length_m)),
      solver(Matrix6d(scale.asDiagonal() * hessian_f * scale.asDiagonal())),
      curvature(solver.eigenvalues().cwiseAbs()),
      largest(curvature.maxCoeff()) {}

P2dNdt::P2dNdt(const P2dNdtParams& params)
    : params_(params),
      mode_(neighbourModeFromName(params.neighbour_search)),
      pool_(params.num_threads > 1 ? std::make_shared<ChunkPool>(params.num_threads - 1)
                                   : nullptr) {}

int P2dNdt::setSource(const PointCloudXYZ& source_sensor, const std::vector<uint8_t>& height_only) {
  if (!height_only.empty() && height_only.size() != source_sensor.size())
    throw std::invalid_argument("P2dNdt: height_only needs one flag per source point");
  const bool flagged = !height_only.empty();
  double sum_squared_range = 0.0;
  points_.clear();
  height_only_.clear();
  points_.reserve(source_sensor.size());
  for (size_t i = 0; i < source_sensor.size(); ++i) {
    // Sensor ranges are < 1 km; larger values are corrupt fields, not geometry.
    const Eigen::Vector3f& p = source_sensor[i];
    if (!p.allFinite() || !(p.cwiseAbs().maxCoeff() < 1e4f)) continue;
    points_.push_back(p);
    sum_squared_range += p.cast<double>().squaredNorm();
    if (flagged) height_only_.push_back(height_only[i] != 0);
  }
  rms_range_m_ = points_.empty() ? 1.0 : std::sqrt(sum_squared_range / points_.size());
  return static_cast<int>(points_.size());
}

void P2dNdt::groupSourceByVoxel(const NdtVoxelMap& map, const Eigen::Isometry3d& pose) {
  // A counting sort by the voxel each point falls in at `pose`, in order of first appearance:
  // deterministic, O(n), and the pose moves little during the alignment.
  group_index_.clear();
  group_index_.reserve(points_.size() / 4 + 16);
  std::vector<int> group_of(points_.size()), group_sizes;
  for (size_t i = 0; i < points_.size(); ++i) {
    uint64_t key = ~0ull;  // points outside the key range form one group
    map.keyOf(pose * points_[i].cast<double>(), &key);
    bool inserted = false;
    group_of[i] =
        group_index_.findOrInsert(key, static_cast<int32_t>(group_sizes.size()), &inserted);
    if (inserted) group_sizes.push_back(0);
    ++group_sizes[group_of[i]];
  }
  std::vector<int> next(group_sizes.size(), 0);
  for (size_t g = 1; g < group_sizes.size(); ++g) next[g] = next[g - 1] + group_sizes[g - 1];
  grouped_.resize(points_.size());
  grouped_flags_.resize(height_only_.size());
  for (size_t i = 0; i < points_.size(); ++i) {
    const int slot = next[group_of[i]]++;
    grouped_[slot] = points_[i];
    if (!height_only_.empty()) grouped_flags_[slot] = height_only_[i];
  }
  points_.swap(grouped_);
  height_only_.swap(grouped_flags_);
}

NdtResult P2dNdt::align(const NdtVoxelMap& map, const PointCloudXYZ& source_sensor,
                        const Eigen::Isometry3d& initial_guess,
                        const std::vector<uint8_t>& height_only,
                        const Eigen::Isometry3d* unobserved_from) {
  const auto start = std::chrono::steady_clock::now();
  NdtResult result;
  result.pose = initial_guess;
  result.valid_points = setSource(source_sensor, height_only);
  if (result.valid_points < params_.min_valid_points) {
    result.reason = "too_few_points";
    result.detail = format("%.0f finite points < min_valid_points %.0f", result.valid_points,
                           params_.min_valid_points);
  } else if (map.usableVoxelCount() == 0) {
    result.reason = "no_correspondences";
    result.detail = "the map has no usable voxel";
  } else if (!initial_guess.matrix().allFinite()) {
    result.reason = "diverged";
    result.detail = "the initial guess is not finite";
  } else {
    cache_.reset(&map, mode_);  // the map may have changed since the last alignment
    groupSourceByVoxel(map, initial_guess);
    const NewtonOutcome outcome = runNewton(map, initial_guess);
    finish(map, outcome, &result);
    if (unobserved_from && result.converged) {
      takeUnobservedFrom(*unobserved_from, hessianAboutResult(outcome), &result);
    }
  }
  result.levels = {{map.resolution(), result.iterations, result.reason}};
  result.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

P2dNdt::NewtonOutcome P2dNdt::runNewton(const NdtVoxelMap& map, const Eigen::Isometry3d& guess) {
  NewtonOutcome out = NewtonOutcome::startingAt(guess);
  const size_t stride = static_cast<size_t>(params_.subset_stride);
  bool from_subset = stride > 1 &&
                     points_.size() / stride >= static_cast<size_t>(params_.subset_min_points) &&
                     approachOnSubset(map, guess, &out);
  out.reason.clear();
  out.detail.clear();
  if (from_subset) {
    out.at_pose = evaluateAndKeepNeighbours(map, out.pose, out.center, true);
    // A scene that observes a direction weakly (a tunnel's axis) is registered from the guess
    // on every point: along such a direction the subset's score is too flat and too noisy,
    // its Newton run wanders off (1-2 m along the simulated tunnel) into another optimum.
    from_subset = weakestCurvatureRatio(hessianAboutResult(out), rms_range_m_) >=
                  params_.subset_min_curvature_ratio;
  }
  if (!from_subset) {
    const int wasted = out.iterations;  // the sparse run failed or is not used
    out = NewtonOutcome::startingAt(guess);
    out.iterations = out.subset_iterations = wasted;
    out.at_pose = evaluateAndKeepNeighbours(map, out.pose, out.center, true);
  }
  while (newtonIteration(map, guess, 1.0, &out)) {
  }
  return out;
}

bool P2dNdt::approachOnSubset(const NdtVoxelMap& map, const Eigen::Isometry3d& guess,
                              NewtonOutcome* out) {
  // points_ is grouped by voxel: every stride-th point takes about that share of each voxel.
  const size_t stride = static_cast<size_t>(params_.subset_stride);
  grouped_.clear();
  grouped_flags_.clear();
  for (size_t i = 0; i < points_.size(); i += stride) {
    grouped_.push_back(points_[i]);
    if (!height_only_.empty()) grouped_flags_.push_back(height_only_[i]);
  }
  points_.swap(grouped_);
  height_only_.swap(grouped_flags_);
  out->at_pose = evaluateAndKeepNeighbours(map, out->pose, out->center, true);
  while (newtonIteration(map, guess, params_.subset_epsilon_scale, out)) {
  }
  points_.swap(grouped_);
  height_only_.swap(grouped_flags_);
  out->subset_iterations = out->iterations;
  return out->reason == "converged";
}

bool P2dNdt::newtonIteration(const NdtVoxelMap& map, const Eigen::Isometry3d& guess,
                             double epsilon_scale, NewtonOutcome* out) {
  const NdtDerivatives& d = out->at_pose;
  const double min_matched = std::max(1.0, params_.min_overlap_ratio * points_.size());
  if (d.matched_points < min_matched) {
    return out->stop("no_correspondences",
                     format("%.0f of %.0f points near a usable voxel (min ratio %.2f)",
                            d.matched_points, points_.size(), params_.min_overlap_ratio));
  }
  Vector6d step;
  if (!newtonStep(-d.hessian, -d.gradient, rms_range_m_, params_.degenerate_curvature_ratio, &step,
                  &out->degenerate_directions)) {
    return out->stop("not_positive_definite", "the Hessian has no usable curvature");
  }
  const double step_m = step.head<3>().norm(), step_rad = step.tail<3>().norm();
  if (step_m < epsilon_scale * params_.translation_epsilon_m &&
      step_rad < epsilon_scale * params_.rotation_epsilon_rad) {
    return out->stop("converged", format("Newton step %.2g m, %.2g rad", step_m, step_rad));
  }
  if (out->iterations - out->subset_iterations >= params_.max_iterations) {  // per point set
    return out->stop("max_iterations",
                     format("last Newton step %.2g m, %.2g rad", step_m, step_rad));
  }
  // Long steps (flat or degenerate directions) are shortened, keeping their direction.
  step *= std::min({1.0, params_.max_step_translation_m / std::max(step_m, 1e-12),
                    params_.max_step_rotation_rad / std::max(step_rad, 1e-12)});
  // The full Newton step first, evaluated with its Hessian: on a Newton path it nearly always
  // passes the line search's own test, and then its derivatives serve the next iteration
  // (only the points that changed voxels are summed again) instead of costing a search
  // evaluation and a fresh evaluation at the same pose.
  const Eigen::Isometry3d full_step_pose = applyIncrement(out->pose, step, out->center);
  const NdtDerivatives at_full_step = evaluateWithKeptNeighbours(full_step_pose, out->center, true);
  MoreThuenteParams line_params;
  const LineSample at_zero{0.0, -out->at_pose.score, -out->at_pose.gradient.dot(step)};
  const LineSample at_one{1.0, -at_full_step.score, -at_full_step.gradient.dot(step)};
  if (wolfeConditionsHold(at_zero, at_one, line_params)) {
    out->pose = full_step_pose;
    out->at_pose = reassociateKeptNeighbours(out->pose, out->center, at_full_step);
  } else {
    const double length = searchStepLength(*out, step, at_one);
    if (!(length > 0.0)) {
      const bool tiny = step_m < 10.0 * epsilon_scale * params_.translation_epsilon_m &&
                        step_rad < 10.0 * epsilon_scale * params_.rotation_epsilon_rad;
      return out->stop(
          tiny ? "converged" : "diverged",
          format("no decrease along a Newton step of %.2g m, %.2g rad", step_m, step_rad));
    }
    out->pose = applyIncrement(out->pose, length * step, out->center);
    out->at_pose = evaluateAndKeepNeighbours(map, out->pose, out->center, true);  // re-associate
  }
  ++out->iterations;
  const double moved_m = (out->pose.translation() - guess.translation()).norm();
  const double turned_rad = rotationAngle(out->pose.linear(), guess.linear());
  if (moved_m > params_.max_correction_m || turned_rad > params_.max_correction_rad) {
    return out->stop("diverged",
                     format("moved %.2f m, %.3f rad from the initial guess", moved_m, turned_rad));
  }
  return true;
}

double P2dNdt::searchStepLength(const NewtonOutcome& out, const Vector6d& step,
                                const LineSample& at_full_step) const {
  // phi(a) = -score(exp(a step) pose), phi'(a) = -gradient . step in the same chart, with
  // the neighbour voxels kept from the current pose: smooth in a, as the line search assumes.
  auto phi = [&](double a) {
    if (a == at_full_step.step) return at_full_step;  // the search starts there: known
    const NdtDerivatives trial = evaluateWithKeptNeighbours(
        applyIncrement(out.pose, a * step, out.center), out.center, false);
    return LineSample{a, -trial.score, -trial.gradient.dot(step)};
  };
  MoreThuenteParams line_params;
  line_params.max_evaluations = params_.max_line_search_evaluations;
  const LineSample at_zero{0.0, -out.at_pose.score, -out.at_pose.gradient.dot(step)};
  return moreThuenteSearch(phi, at_zero, 1.0, line_params).accepted.step;
}

Matrix6d P2dNdt::hessianAboutResult(const NewtonOutcome& outcome) {
  // Re-express the Hessian of -score about the final sensor origin c' (the chart of the
  // result): increments map as delta' = A delta with A = [I, -[c'-c]x; 0, I].
  Matrix6d a_inverse = Matrix6d::Identity();
  a_inverse.topRightCorner<3, 3>() = skew(outcome.pose.translation() - outcome.center);
  return a_inverse.transpose() * (-outcome.at_pose.hessian) * a_inverse;
}

void P2dNdt::takeUnobservedFrom(const Eigen::Isometry3d& anchor, const Matrix6d& hessian_f,
                                NdtResult* result) const {
  // The same scaled curvature test as newtonStep, on the Hessian of -score in the chart about
  // the result's sensor origin, where the increment to the anchor is taken.
  const ScaledCurvature scaled(hessian_f, rms_range_m_);
  const Vector6d& scale = scaled.scale;
  const Vector6d& curvature = scaled.curvature;
  const double largest = scaled.largest;
  const auto& solver = scaled.solver;
  if (!(largest > 0.0)) return;
  Matrix6d projector_scaled = Matrix6d::Zero();
  int unobserved = 0;
  for (int i = 0; i < 6; ++i) {
    if (curvature(i) >= params_.degenerate_curvature_ratio * largest) continue;
    projector_scaled += solver.eigenvectors().col(i) * solver.eigenvectors().col(i).transpose();
    ++unobserved;
  }
  if (unobserved == 0) return;
  const Eigen::Vector3d center = result->pose.translation();
  Vector6d to_anchor;  // anchor = applyIncrement(pose, to_anchor, center)
  to_anchor.head<3>() = anchor.translation() - center;
  const Eigen::AngleAxisd turn(anchor.linear() * result->pose.linear().transpose());
  to_anchor.tail<3>() = turn.angle() * turn.axis();
  const Vector6d along_unobserved =
      scale.asDiagonal() * projector_scaled * scale.cwiseInverse().asDiagonal() * to_anchor;
  result->pose = applyIncrement(result->pose, along_unobserved, center);
  result->unobserved_directions = unobserved;
}

void P2dNdt::finish(const NdtVoxelMap& map, const NewtonOutcome& outcome, NdtResult* result) const {
  const NdtDerivatives& d = outcome.at_pose;
  result->pose = outcome.pose;
  result->pose.linear() = Eigen::Quaterniond(outcome.pose.linear()).normalized().matrix();
  result->iterations = outcome.iterations;
  result->subset_iterations = outcome.subset_iterations;
  result->degenerate_directions = outcome.degenerate_directions;
  result->score = d.score;
  result->transformation_probability = d.score / result->valid_points;
  result->matched_points = d.matched_points;
  result->overlap_ratio = static_cast<double>(d.matched_points) / result->valid_points;
  result->nvtl = nearestVoxelLikelihood(d);
  result->reason = outcome.reason;
  result->detail = outcome.detail;

  const Matrix6d hessian = hessianAboutResult(outcome);
  result->covariance = Matrix6d::Identity() * 1e4;  // "unknown" unless the Hessian is PD
  if (!std::isfinite(d.score) || !hessian.allFinite()) {
    result->reason = "diverged";
    result->detail = "non-finite score or Hessian";
    result->converged = false;
    return;
  }
  Eigen::SelfAdjointEigenSolver<Matrix6d> solver(hessian);
  result->hessian_eigenvalues = solver.eigenvalues();
  const double largest = solver.eigenvalues()(5), smallest = solver.eigenvalues()(0);
  const bool optimised = result->reason == "converged" || result->reason == "max_iterations";
  if (optimised && result->nvtl < params_.min_nvtl) {
    // A local optimum in the wrong place looks converged; its fit is much poorer.
    result->reason = "low_score";
    result->detail = format("NVTL %.3f < min_nvtl %.3f", result->nvtl, params_.min_nvtl);
  }
  if (!(smallest > 1e-12 * largest) || !(largest > 0.0)) {
    if (optimised) {
      result->reason = "not_positive_definite";
      result->detail = format("Hessian eigenvalues %.3g .. %.3g", smallest, largest);
    }
  } else {
    const NdtScoreConstants k = NdtScoreConstants::make(params_.outlier_ratio, map.resolution());
    const Matrix6d& v = solver.eigenvectors();
    result->covariance = params_.covariance_scale * std::abs(k.d1) * k.d2 *
                         (v * solver.eigenvalues().cwiseInverse().asDiagonal() * v.transpose());
  }
  result->converged = result->reason == "converged";
}

}  // namespace ins_ndt_fdie
