/** @brief Errors of an estimate against a reference, at the sparser one's epochs; statistics. */
#include <ins_ndt_fdie/attitude.h>
#include <ins_ndt_fdie/evaluation.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace ins_ndt_fdie {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double lerp(double from, double to, double fraction) { return from + fraction * (to - from); }

/** Interpolates along the shorter arc, so 359° -> 1° passes through 0°, not 180°. */
double lerpAngleDeg(double from_deg, double to_deg, double fraction) {
  return from_deg + fraction * wrapDeg180(to_deg - from_deg);
}

double wrapDeg360(double angle_deg) {
  const double wrapped = std::fmod(angle_deg, 360.0);
  return wrapped < 0.0 ? wrapped + 360.0 : wrapped;
}

bool isFinite(const Geodetic& g) {
  return std::isfinite(g.latitude_deg) && std::isfinite(g.longitude_deg) &&
         std::isfinite(g.height_m);
}

TrajectoryRecord interpolateRecord(const TrajectoryRecord& before, const TrajectoryRecord& after,
                                   double time_s) {
  const double f = (time_s - before.time_s) / (after.time_s - before.time_s);
  TrajectoryRecord r;
  r.time_s = time_s;
  // Linear in lat/lon/height: over the <= few-second gaps allowed the chord error is micrometres.
  r.position.latitude_deg = lerp(before.position.latitude_deg, after.position.latitude_deg, f);
  r.position.longitude_deg =
      wrapDeg180(lerpAngleDeg(before.position.longitude_deg, after.position.longitude_deg, f));
  r.position.height_m = lerp(before.position.height_m, after.position.height_m, f);
  r.vel_east_mps = lerp(before.vel_east_mps, after.vel_east_mps, f);
  r.vel_north_mps = lerp(before.vel_north_mps, after.vel_north_mps, f);
  r.vel_up_mps = lerp(before.vel_up_mps, after.vel_up_mps, f);
  r.roll_deg = wrapDeg180(lerpAngleDeg(before.roll_deg, after.roll_deg, f));
  r.pitch_deg = lerp(before.pitch_deg, after.pitch_deg, f);
  r.heading_deg = wrapDeg360(lerpAngleDeg(before.heading_deg, after.heading_deg, f));
  return r;
}

/**
 * Unit vector (east, north) of the reference's direction of travel: its course when it moves
 * fast enough for the velocity direction to be meaningful, else its heading. False if neither.
 */
bool referenceForward(const TrajectoryRecord& reference, double min_speed_for_course_mps,
                      double& forward_east, double& forward_north) {
  const double speed_mps = std::hypot(reference.vel_east_mps, reference.vel_north_mps);
  if (std::isfinite(speed_mps) && speed_mps > 0.0 && speed_mps >= min_speed_for_course_mps) {
    forward_east = reference.vel_east_mps / speed_mps;
    forward_north = reference.vel_north_mps / speed_mps;
    return true;
  }
  if (!std::isfinite(reference.heading_deg)) return false;
  forward_east = std::sin(reference.heading_deg * kDegToRad);  // heading is clockwise from north
  forward_north = std::cos(reference.heading_deg * kDegToRad);
  return true;
}

EpochError epochError(const TrajectoryRecord& reference, const TrajectoryRecord& estimate,
                      double min_speed_for_course_mps) {
  const Eigen::Vector3d enu_m = enuDifference(reference.position, estimate.position);
  EpochError e;
  e.time_s = estimate.time_s;
  e.east_m = enu_m.x();
  e.north_m = enu_m.y();
  e.up_m = enu_m.z();
  double forward_east = 0.0, forward_north = 0.0;
  if (referenceForward(reference, min_speed_for_course_mps, forward_east, forward_north)) {
    e.along_m = e.east_m * forward_east + e.north_m * forward_north;
    // Right of forward (fe, fn) is (fn, -fe): east is to the right when driving north.
    e.cross_m = e.east_m * forward_north - e.north_m * forward_east;
  } else {
    e.along_m = e.cross_m = kNaN;  // skipped by computeStatistics, visible in its count
  }
  e.horizontal_m = std::hypot(e.east_m, e.north_m);
  e.spatial_m = enu_m.norm();
  return e;
}

std::string formatSpan(const Trajectory& trajectory) {
  double first = std::numeric_limits<double>::infinity(), last = -first;
  for (const TrajectoryRecord& r : trajectory) {
    if (!std::isfinite(r.time_s)) continue;
    first = std::min(first, r.time_s);
    last = std::max(last, r.time_s);
  }
  char text[96];
  std::snprintf(text, sizeof(text), "[%.3f, %.3f]", first, last);
  return text;
}

/** The reference must be usable by the binary search of interpolateTrajectory. */
void requireUsableInputs(const std::string& name, const Trajectory& reference,
                         const Trajectory& estimate) {
  if (reference.empty())
    throw std::runtime_error("evaluating '" + name + "': the reference trajectory is empty");
  if (estimate.empty()) throw std::runtime_error("estimate '" + name + "' is empty");
  for (size_t i = 0; i < reference.size(); ++i) {
    const bool finite = std::isfinite(reference[i].time_s);
    if (finite && (i == 0 || reference[i].time_s >= reference[i - 1].time_s)) continue;
    char text[160];
    std::snprintf(text, sizeof(text), "the reference is not in time order at epoch %zu (t = %.6f)",
                  i, reference[i].time_s);
    throw std::runtime_error("evaluating '" + name + "': " + text);
  }
}

std::runtime_error nothingEvaluatedError(const std::string& name, const Trajectory& reference,
                                         const Trajectory& estimate,
                                         const SolutionEvaluation& result,
                                         const EvaluationOptions& options) {
  const double first_ref = reference.front().time_s, last_ref = reference.back().time_s;
  const bool overlaps = std::any_of(estimate.begin(), estimate.end(), [&](const auto& r) {
    return r.time_s >= first_ref && r.time_s <= last_ref;
  });
  const std::string spans = "estimate '" + name + "' " + formatSpan(estimate) +
                            " does not overlap the reference " + formatSpan(reference);
  if (!overlaps) return std::runtime_error(spans);
  char detail[240];
  if (result.evaluated_at == EvaluationEpochs::kReference) {
    std::snprintf(detail, sizeof(detail),
                  " at any evaluable reference epoch: %zu fall in gaps of the estimate or are "
                  "invalid, %zu estimate epochs have a non-finite time or position",
                  result.outside_estimate, result.invalid_estimate);
  } else {
    std::snprintf(detail, sizeof(detail),
                  " at any evaluable epoch: %zu epochs fall in reference gaps longer than %.3f s "
                  "or on invalid reference positions, %zu have a non-finite time or position",
                  result.outside_reference, options.max_reference_gap_s, result.invalid_estimate);
  }
  return std::runtime_error(spans + detail);
}

}  // namespace

const char* toString(ErrorComponent c) {
  static const char* const kNames[kErrorComponentCount] = {"E",     "N",  "U", "Along",
                                                           "Cross", "2D", "3D"};
  const auto index = static_cast<size_t>(c);
  return index < kErrorComponentCount ? kNames[index] : "?";
}

double componentOf(const EpochError& e, ErrorComponent c) {
  switch (c) {
    case ErrorComponent::kEast:
      return e.east_m;
    case ErrorComponent::kNorth:
      return e.north_m;
    case ErrorComponent::kUp:
      return e.up_m;
    case ErrorComponent::kAlong:
      return e.along_m;
    case ErrorComponent::kCross:
      return e.cross_m;
    case ErrorComponent::k2D:
      return e.horizontal_m;
    case ErrorComponent::k3D:
      return e.spatial_m;
  }
  return kNaN;
}

bool interpolateTrajectory(const Trajectory& reference, double time_s, double max_gap_s,
                           TrajectoryRecord& out) {
  if (reference.empty() || !std::isfinite(time_s)) return false;
  const auto after =
      std::lower_bound(reference.begin(), reference.end(), time_s,
                       [](const TrajectoryRecord& record, double t) { return record.time_s < t; });
  if (after == reference.end()) return false;  // later than the last epoch
  if (after->time_s == time_s) {               // exact hit, including either end
    out = *after;
    return true;
  }
  if (after == reference.begin()) return false;  // earlier than the first epoch
  const TrajectoryRecord& before = *(after - 1);
  if (after->time_s - before.time_s > max_gap_s) return false;
  out = interpolateRecord(before, *after, time_s);
  return true;
}

double medianEpochInterval(const Trajectory& trajectory) {
  std::vector<double> times;
  times.reserve(trajectory.size());
  for (const TrajectoryRecord& r : trajectory)
    if (std::isfinite(r.time_s)) times.push_back(r.time_s);
  std::sort(times.begin(), times.end());
  std::vector<double> intervals;
  for (size_t i = 1; i < times.size(); ++i)
    if (times[i] > times[i - 1]) intervals.push_back(times[i] - times[i - 1]);
  if (intervals.empty()) return kNaN;
  const auto middle = intervals.begin() + static_cast<std::ptrdiff_t>(intervals.size() / 2);
  std::nth_element(intervals.begin(), middle, intervals.end());
  return *middle;
}

const char* toString(EvaluationEpochs epochs) {
  switch (epochs) {
    case EvaluationEpochs::kAuto:
      return "auto";
    case EvaluationEpochs::kEstimate:
      return "estimate";
    case EvaluationEpochs::kReference:
      return "reference";
  }
  return "?";
}

namespace {

/** kEstimate or kReference for these inputs (kAuto: the sparser one's epochs). */
EvaluationEpochs chooseEpochs(const Trajectory& reference, const Trajectory& estimate,
                              const EvaluationOptions& options) {
  if (options.epochs != EvaluationEpochs::kAuto) return options.epochs;
  const double reference_interval = medianEpochInterval(reference);
  const double estimate_interval = medianEpochInterval(estimate);
  const bool sparser = std::isfinite(reference_interval) && std::isfinite(estimate_interval) &&
                       reference_interval > options.sparse_reference_ratio * estimate_interval;
  return sparser ? EvaluationEpochs::kReference : EvaluationEpochs::kEstimate;
}

/** Errors at the estimate's epochs against the interpolated reference. */
void evaluateAtEstimateEpochs(const Trajectory& reference, const Trajectory& estimate,
                              const EvaluationOptions& options, SolutionEvaluation& result) {
  TrajectoryRecord reference_now;
  for (const TrajectoryRecord& estimate_now : estimate) {
    if (!std::isfinite(estimate_now.time_s) || !isFinite(estimate_now.position)) {
      ++result.invalid_estimate;
      continue;
    }
    if (!interpolateTrajectory(reference, estimate_now.time_s, options.max_reference_gap_s,
                               reference_now) ||
        !isFinite(reference_now.position)) {
      ++result.outside_reference;
      continue;
    }
    result.epochs.push_back(
        epochError(reference_now, estimate_now, options.min_speed_for_course_mps));
  }
}

/** Errors at the reference's epochs against the interpolated estimate (its valid epochs). */
void evaluateAtReferenceEpochs(const Trajectory& reference, const Trajectory& estimate,
                               const EvaluationOptions& options, SolutionEvaluation& result) {
  Trajectory valid_estimate;
  valid_estimate.reserve(estimate.size());
  for (const TrajectoryRecord& r : estimate) {
    if (std::isfinite(r.time_s) && isFinite(r.position)) {
      valid_estimate.push_back(r);
    } else {
      ++result.invalid_estimate;
    }
  }
  std::stable_sort(
      valid_estimate.begin(), valid_estimate.end(),
      [](const TrajectoryRecord& a, const TrajectoryRecord& b) { return a.time_s < b.time_s; });
  const double max_gap_s = options.max_estimate_gap_s > 0.0
                               ? options.max_estimate_gap_s
                               : 2.5 * medianEpochInterval(valid_estimate);
  TrajectoryRecord estimate_now;
  for (const TrajectoryRecord& reference_now : reference) {
    if (!std::isfinite(reference_now.time_s) || !isFinite(reference_now.position) ||
        !interpolateTrajectory(valid_estimate, reference_now.time_s, max_gap_s, estimate_now)) {
      ++result.outside_estimate;
      continue;
    }
    result.epochs.push_back(
        epochError(reference_now, estimate_now, options.min_speed_for_course_mps));
  }
}

}  // namespace

SolutionEvaluation evaluateSolution(const std::string& name, const Trajectory& reference,
                                    const Trajectory& estimate, const EvaluationOptions& options) {
  requireUsableInputs(name, reference, estimate);
  SolutionEvaluation result;
  result.name = name;
  result.estimate_epochs = estimate.size();
  result.reference_epochs = reference.size();
  result.evaluated_at = chooseEpochs(reference, estimate, options);
  if (result.evaluated_at == EvaluationEpochs::kReference) {
    evaluateAtReferenceEpochs(reference, estimate, options, result);
  } else {
    evaluateAtEstimateEpochs(reference, estimate, options, result);
  }
  if (result.epochs.empty())
    throw nothingEvaluatedError(name, reference, estimate, result, options);
  for (size_t c = 0; c < kErrorComponentCount; ++c)
    result.stats[c] = computeStatistics(result.epochs, static_cast<ErrorComponent>(c));
  return result;
}

ErrorStatistics computeStatistics(const std::vector<EpochError>& epochs, ErrorComponent c) {
  double sum_abs = 0.0, sum_signed = 0.0, sum_squares = 0.0;
  ErrorStatistics s;
  s.min = std::numeric_limits<double>::infinity();
  s.max = -s.min;
  for (const EpochError& e : epochs) {
    const double value = componentOf(e, c);
    if (!std::isfinite(value)) continue;  // e.g. along/cross without a reference direction
    const double magnitude = std::abs(value);
    s.min = std::min(s.min, magnitude);
    s.max = std::max(s.max, magnitude);
    sum_abs += magnitude;
    sum_signed += value;
    sum_squares += value * value;
    ++s.count;
  }
  if (s.count == 0) {
    s.min = s.max = s.mean = s.std = s.rmse = s.bias = kNaN;
    return s;
  }
  const double n = static_cast<double>(s.count);
  s.mean = sum_abs / n;
  s.bias = sum_signed / n;
  s.rmse = std::sqrt(sum_squares / n);
  // Second pass: a one-pass variance cancels badly when the spread is small against the mean.
  double sum_deviation_squares = 0.0;
  for (const EpochError& e : epochs) {
    const double value = componentOf(e, c);
    if (std::isfinite(value)) sum_deviation_squares += std::pow(std::abs(value) - s.mean, 2);
  }
  s.std = std::sqrt(sum_deviation_squares / n);  // population STD, as RMSE is a population value
  return s;
}

double improvementPercent(double baseline_rmse, double candidate_rmse) {
  if (!std::isfinite(baseline_rmse) || !std::isfinite(candidate_rmse) || baseline_rmse == 0.0)
    return kNaN;
  return (baseline_rmse - candidate_rmse) / baseline_rmse * 100.0;
}

}  // namespace ins_ndt_fdie
