/** @brief The epochs of one navigation solution as timed poses, read back with a gap limit. */
#pragma once

#include <ins_ndt_fdie/pose_timeline.h>

#include <deque>
#include <optional>
#include <utility>

namespace ins_ndt_fdie {

/**
 * Body poses of one solution in time order. at(t) interpolates between the two epochs around t
 * only if they are at most max_gap_s apart (an epoch at t itself always answers): a scan the
 * solution skipped (e.g. the FDE excluded it) gets no pose from its neighbours.
 */
class SolutionTrack {
 public:
  explicit SolutionTrack(double max_age_s = 1e9) : max_age_s_(max_age_s) {}
  /** Appends an epoch; non-finite poses and stamps that do not increase are refused (false). */
  bool add(Time t, const Eigen::Isometry3d& body_in_map);
  std::optional<Eigen::Isometry3d> at(Time t, double max_gap_s) const;
  /**
   * The pose at t of this (sparser) track from `dense`: dense's pose at t corrected by this
   * track's correction of dense (this * dense^-1, in the map frame) interpolated between this
   * track's epochs around t, at most max_gap_s apart (an epoch at t answers itself). What the
   * RTS smoother's epochs (at the filter's updates) give the scans between them; nothing if
   * either track has no pose there (dense: within dense_max_gap_s).
   */
  std::optional<Eigen::Isometry3d> correcting(const SolutionTrack& dense, Time t, double max_gap_s,
                                              double dense_max_gap_s) const;
  Time newest() const { return poses_.empty() ? -1e300 : poses_.back().first; }
  bool empty() const { return poses_.empty(); }
  size_t size() const { return poses_.size(); }

 private:
  using Epoch = std::pair<Time, Eigen::Isometry3d>;
  /** The epochs around a time: both the same epoch when one is at the time itself. */
  struct Bracket {
    const Epoch *before, *after;
    double fraction(Time t) const { return (t - before->first) / (after->first - before->first); }
  };
  /** The epochs around t at most max_gap_s apart (or the epoch at t); nothing otherwise. */
  std::optional<Bracket> bracket(Time t, double max_gap_s) const;

  double max_age_s_;
  std::deque<Epoch> poses_;
};

}  // namespace ins_ndt_fdie
