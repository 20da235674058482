/** @brief SolutionTrack: timed poses with gap-limited interpolation. */
#include "solution_track.h"

#include <algorithm>
#include <cmath>

namespace ins_ndt_fdie {

bool SolutionTrack::add(Time t, const Eigen::Isometry3d& body_in_map) {
  if (!std::isfinite(t) || !body_in_map.matrix().allFinite()) return false;
  if (!poses_.empty() && !(t > poses_.back().first)) return false;
  poses_.emplace_back(t, body_in_map);
  while (poses_.front().first < t - max_age_s_) poses_.pop_front();
  return true;
}

std::optional<SolutionTrack::Bracket> SolutionTrack::bracket(Time t, double max_gap_s) const {
  if (poses_.empty() || !std::isfinite(t)) return std::nullopt;
  const auto after = std::lower_bound(poses_.begin(), poses_.end(), t,
                                      [](const auto& p, Time v) { return p.first < v; });
  if (after != poses_.end() && after->first == t) return Bracket{&*after, &*after};
  if (after == poses_.begin() || after == poses_.end()) return std::nullopt;
  const auto before = std::prev(after);
  if (after->first - before->first > max_gap_s) return std::nullopt;
  return Bracket{&*before, &*after};
}

std::optional<Eigen::Isometry3d> SolutionTrack::at(Time t, double max_gap_s) const {
  const auto b = bracket(t, max_gap_s);
  if (!b) return std::nullopt;
  if (b->before == b->after) return b->before->second;
  return interpolatePose(b->before->second, b->after->second, b->fraction(t));
}

std::optional<Eigen::Isometry3d> SolutionTrack::correcting(const SolutionTrack& dense, Time t,
                                                           double max_gap_s,
                                                           double dense_max_gap_s) const {
  const auto b = bracket(t, max_gap_s);
  if (!b) return std::nullopt;
  if (b->before == b->after) return b->before->second;
  const auto dense_t = dense.at(t, dense_max_gap_s);
  const auto dense_before = dense.at(b->before->first, dense_max_gap_s);
  const auto dense_after = dense.at(b->after->first, dense_max_gap_s);
  if (!dense_t || !dense_before || !dense_after) return std::nullopt;
  const Eigen::Isometry3d correction_before = b->before->second * dense_before->inverse();
  const Eigen::Isometry3d correction_after = b->after->second * dense_after->inverse();
  return interpolatePose(correction_before, correction_after, b->fraction(t)) * *dense_t;
}

}  // namespace ins_ndt_fdie
