/** @brief A time-ordered buffer of poses with interpolation (slerp), for priors and deskew. */
#pragma once

#include <ins_ndt_fdie/types.h>

#include <deque>
#include <optional>

namespace ins_ndt_fdie {

/**
 * Poses in time order (older ones pruned beyond `max_age_s` behind the newest). `at(t)`
 * interpolates between the bracketing poses (linear position, slerp attitude); outside the
 * span it extrapolates with the last (or first) two poses' velocity, but only up to
 * `max_extrapolation_s`: beyond that it returns nothing.
 */
class PoseTimeline {
 public:
  explicit PoseTimeline(double max_age_s = 10.0, double max_extrapolation_s = 0.2);

  /** Appends a pose; stamps that do not increase are ignored (returns false). */
  bool add(Time t, const Eigen::Isometry3d& pose);
  std::optional<Eigen::Isometry3d> at(Time t) const;
  /**
   * As at(), but after the newest pose it extrapolates with the motion from the newest pose at
   * least `baseline_s` older than the newest (or the oldest) to the newest: a velocity averaged
   * over several poses, so an error of the newest pose is extrapolated with a gain of
   * (t - newest) / baseline instead of (t - newest) / last interval (a constant-velocity prior
   * fed by its own registrations is then stable: with the last two poses an alternating error
   * grows by about 2x the registration's sensitivity to its guess per scan).
   */
  std::optional<Eigen::Isometry3d> extrapolated(Time t, double baseline_s) const;

  bool empty() const { return poses_.empty(); }
  size_t size() const { return poses_.size(); }
  Time newest() const { return poses_.empty() ? -1e300 : poses_.back().first; }
  Time oldest() const { return poses_.empty() ? 1e300 : poses_.front().first; }
  void clear() { poses_.clear(); }

 private:
  double max_age_s_, max_extrapolation_s_;
  std::deque<std::pair<Time, Eigen::Isometry3d>> poses_;
};

/** Interpolates (f in [0,1]) or extrapolates (f outside) between two poses. */
Eigen::Isometry3d interpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double f);

}  // namespace ins_ndt_fdie
