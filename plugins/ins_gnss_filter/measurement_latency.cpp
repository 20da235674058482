/** @brief PropagatedVelocityTrack and LatencyEstimator: a grid fit of the measurement delay. */
#include "measurement_latency.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace ins_ndt_fdie::ins {

void PropagatedVelocityTrack::add(Time t, const Eigen::Vector3d& increment_ned) {
  if (!std::isfinite(t) || !increment_ned.allFinite()) return;
  if (!samples_.empty() && t <= samples_.back().t) return;
  sum_ += increment_ned;
  samples_.push_back({t, sum_});
  while (samples_.size() > 2 && samples_.front().t < t - span_s_) samples_.pop_front();
}

std::optional<Eigen::Vector3d> PropagatedVelocityTrack::at(Time t) const {
  if (samples_.empty() || t < samples_.front().t || t > samples_.back().t) return std::nullopt;
  const auto after = std::lower_bound(samples_.begin(), samples_.end(), t,
                                      [](const Sample& s, Time value) { return s.t < value; });
  if (after->t == t || after == samples_.begin()) return after->v;
  const Sample& a = *(after - 1);
  const double w = (t - a.t) / (after->t - a.t);
  return Eigen::Vector3d(a.v + w * (after->v - a.v));
}

std::optional<Eigen::Vector3d> PropagatedVelocityTrack::change(Time a, Time b) const {
  const std::optional<Eigen::Vector3d> va = at(a), vb = at(b);
  if (!va || !vb) return std::nullopt;
  return Eigen::Vector3d(*vb - *va);
}

void PropagatedVelocityTrack::reset() {
  samples_.clear();
  sum_.setZero();
}

LatencyEstimator::LatencyEstimator(const LatencyEstimatorParams& params, double initial_latency_s)
    : params_(params), latency_s_(initial_latency_s) {}

void LatencyEstimator::add(Time t, const Eigen::VectorXd& measured,
                           const Eigen::MatrixXd& projection,
                           const PropagatedVelocityTrack& track) {
  if (!std::isfinite(t) || !measured.allFinite() || !projection.allFinite() ||
      projection.rows() != measured.size() || projection.cols() != 3)
    return;
  if (!recent_.empty() && (t <= recent_.back().t || recent_.back().y.size() != measured.size()))
    recent_.clear();
  while (!recent_.empty() && recent_.front().t < t - params_.max_pair_interval_s)
    recent_.pop_front();
  // The latest earlier measurement at least min_pair_span_s back; the pair needs the track
  // over its whole interval shifted by any latency searched.
  for (auto it = recent_.rbegin(); it != recent_.rend(); ++it) {
    if (t - it->t < params_.min_pair_span_s) continue;
    if (track.at(it->t - params_.max_latency_s) && track.at(t))
      pairs_.push_back({it->t, t, measured - it->y, projection});
    break;
  }
  recent_.push_back({t, measured});
  while (!pairs_.empty() && pairs_.front().t_to < t - params_.window_s) pairs_.pop_front();
  if (t - last_solve_t_ >= params_.solve_interval_s &&
      static_cast<int>(pairs_.size()) >= params_.min_pairs) {
    last_solve_t_ = t;
    solve(track);
  }
}

double LatencyEstimator::cost(double tau, const PropagatedVelocityTrack& track, int& dof) const {
  // Residual r_k = measured change - predicted change; the bias term c dt_k, one c per row,
  // is removed in closed form: c = sum r dt / sum dt².
  const int rows = static_cast<int>(pairs_.front().measured_change.size());
  Eigen::VectorXd sum_r_dt = Eigen::VectorXd::Zero(rows);
  double sum_r2 = 0.0, sum_dt2 = 0.0;
  for (const Pair& p : pairs_) {
    const std::optional<Eigen::Vector3d> change = track.change(p.t_from - tau, p.t_to - tau);
    if (!change || p.measured_change.size() != rows) return NAN;
    const Eigen::VectorXd r = p.measured_change - p.projection * *change;
    const double dt = p.t_to - p.t_from;
    sum_r_dt += r * dt;
    sum_r2 += r.squaredNorm();
    sum_dt2 += dt * dt;
  }
  dof = static_cast<int>(pairs_.size()) * rows - rows;
  return sum_r2 - sum_r_dt.squaredNorm() / sum_dt2;
}

void LatencyEstimator::solve(const PropagatedVelocityTrack& track) {
  const int steps = static_cast<int>(std::round(params_.max_latency_s / params_.step_s));
  std::vector<double> costs(static_cast<size_t>(steps) + 1);
  int dof = 0;
  int best = -1;
  for (int i = 0; i <= steps; ++i) {
    costs[static_cast<size_t>(i)] = cost(i * params_.step_s, track, dof);
    if (!std::isfinite(costs[static_cast<size_t>(i)])) return;  // the track does not cover it
    if (best < 0 || costs[static_cast<size_t>(i)] < costs[static_cast<size_t>(best)]) best = i;
  }
  // sigma² = 2 s² / J'' with s² = J_min / dof (the cost is a sum of squares: J ~ (tau-t)² a/2
  // + J_min, Fisher information a / (2 s²)). At the grid's ends the one-sided curvature.
  const int centre = std::clamp(best, 1, steps - 1);
  const double h = params_.step_s;
  const double curvature =
      (costs[static_cast<size_t>(centre) + 1] - 2.0 * costs[static_cast<size_t>(centre)] +
       costs[static_cast<size_t>(centre) - 1]) /
      (h * h);
  const double residual_variance = costs[static_cast<size_t>(best)] / std::max(dof, 1);
  sigma_s_ = curvature > 0.0 ? std::sqrt(2.0 * residual_variance / curvature) : INFINITY;
  if (sigma_s_ <= params_.max_sigma_s) {
    latency_s_ = best * h;
    ++adoptions_;
  }
}

}  // namespace ins_ndt_fdie::ins
