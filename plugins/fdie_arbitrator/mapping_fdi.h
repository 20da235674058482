/** @brief FDI for LiDAR mapping (paper §2.4.1, Fig. 6): height and roll of each NDT pose checked.
 */
#pragma once

#include "fdie_checks.h"

#include <ins_ndt_fdie/types.h>

#include <deque>
#include <string>

namespace ins_ndt_fdie::fdie {

/**
 * What Fig. 6 calls "tform height/roll" and "initial height/roll" is read here as the change of
 * height (map Up) and of roll over the interval since the last accepted scan: of the NDT pose
 * from the last accepted pose (the FDI's own output, in the window's frame) and of the
 * INS/GNSS prior from that scan's prior (in the prior's frame). The window's frame sits off the
 * prior's (its first scans' prior error plus drift), so the two changes are compared, never a
 * pose of one frame with a pose of the other (frame-consistent). Fig. 6 applies one
 * threshold to both the NDT transform and the initial value, so the quantity must be one a
 * correct pose keeps small whatever the terrain: an absolute height is not (it is the road's
 * elevation), and the NDT pose's deviation from the prior is not defined for the prior itself
 * (it is always 0). The scan-to-scan change is: a car moves up by at most grade x distance per
 * scan and its roll (banking) changes slowly, while §2.4 describes NDT's fault as height and
 * roll jumping/drifting off. Per scan and channel (height, roll) independently:
 *   |ndt change| <= threshold                     -> kept (Fig. 6 "continue")
 *   else |prior change| <= threshold, prior usable -> last accepted value + prior change
 *   else                                         -> mean of the last N accepted values,
 *                                                   moved toward the NDT value by at most
 *                                                   the compensation ("average +- compensation")
 * With no history (first scan, or after a gap) the reference is the prior itself: the NDT
 * pose's deviation from the prior is checked and a beyond-threshold value takes the prior's.
 */
struct MappingFdiParams {
  double max_height_change_m = 0.3;  ///< [m] per scan (20 m/s at 10 Hz on a 15 % grade: 0.3 m)
  double max_roll_change_deg = 1.0;  ///< [deg] per scan
  int average_window_scans = 10;     ///< N: accepted values in the running average
  /** [m] at most this far from the average toward the NDT height (0: the average itself). */
  double height_compensation_m = 0.05;
  double roll_compensation_deg = 0.1;  ///< [deg] as height_compensation_m, for roll
  /**
   * [m] The prior counts as within threshold only if its height standard deviation is at most
   * this (a prior from a long GNSS outage is not a reference). 0: not checked (and the prior's
   * covariance is then not needed).
   */
  double max_prior_height_std_m = 0.5;
  double max_prior_roll_std_deg = 1.0;  ///< [deg] as max_prior_height_std_m, for roll
  /** [s] a scan later than this after the last accepted one starts a new history. */
  double history_timeout_s = 2.0;

  template <class V>
  void visit(V& v) {
    v.number("max_height_change_m", max_height_change_m, 1e-4, 100.0);
    v.number("max_roll_change_deg", max_roll_change_deg, 1e-4, 90.0);
    v.integer("average_window_scans", average_window_scans, 1, 10000);
    v.number("height_compensation_m", height_compensation_m, 0.0, 100.0);
    v.number("roll_compensation_deg", roll_compensation_deg, 0.0, 90.0);
    v.number("max_prior_height_std_m", max_prior_height_std_m, 0.0, 1000.0);
    v.number("max_prior_roll_std_deg", max_prior_roll_std_deg, 0.0, 180.0);
    v.number("history_timeout_s", history_timeout_s, 0.0, 3600.0);
  }
};

/** One scan's input: the NDT pose and the INS/GNSS prior it started from, both body -> map. */
struct MappingFdiInput {
  Time t = 0.0;
  Eigen::Isometry3d ndt_body_in_map = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d prior_body_in_map = Eigen::Isometry3d::Identity();
  /** Prior covariance of [position ENU (m), attitude error in map axes (rad)], as the first
   *  and last 3x3 blocks of NavState::covariance; used only with max_prior_*_std > 0. */
  Matrix6d prior_covariance = Matrix6d::Identity() * -1.0;

  /** From the matcher's ScanMatch (pose and prior) and the prior NavState's covariance. */
  static MappingFdiInput from(const ScanMatch& match, const NavState& prior);
};

/** Which branch of Fig. 6 a channel took. */
enum class FdiBranch {
  kKept,             ///< within threshold (or first scan, unchecked: see FdiChannel::reason)
  kReplacedByPrior,  ///< NDT beyond threshold, prior within: last accepted + prior's change
  kAveraged,         ///< both beyond (or prior unusable): average +- compensation
  kRejected,         ///< input unusable: nothing decided (MappingFdiResult::valid false)
};
const char* toString(FdiBranch branch);

/** The decision on one channel (height in m, roll in rad). */
struct FdiChannel {
  FdiBranch branch = FdiBranch::kRejected;
  /**
   * kKept: within_threshold | no_history_prior_unusable (first scan, nothing to check against);
   * kReplacedByPrior: ndt_beyond_prior_within | no_history_ndt_beyond;
   * kAveraged: ndt_and_prior_beyond | ndt_beyond_prior_unusable; kRejected: input_rejected
   */
  std::string reason = "input_rejected";
  std::string detail;      ///< human-readable: the numbers behind the reason
  double reference = 0.0;  ///< last accepted value (no history: the prior's)
  double ndt_value = 0.0, prior_value = 0.0, output_value = 0.0;
  double ndt_change = 0.0;    ///< ndt_value - reference
  double prior_change = 0.0;  ///< prior_value - reference (NaN if the prior is unusable)
  double average = 0.0;       ///< of the history (NaN when empty)
};

struct MappingFdiResult {
  Time t = 0.0;
  /** false: the input was rejected (reason says why); corrected_body_in_map is the prior if it
   *  is usable (has_corrected_pose), and the history is left as it was. */
  bool valid = false;
  bool has_corrected_pose = false;
  std::string reason;  ///< "ok", or why the input was rejected
  /** The NDT pose with height and roll as decided (x, y, yaw, pitch kept from NDT). */
  Eigen::Isometry3d corrected_body_in_map = Eigen::Isometry3d::Identity();
  FdiChannel height, roll;
  int history_size = 0;  ///< accepted scans the decision used (0: first scan or after a gap)
  /** The caller must re-register (re-insert) the scan at corrected_body_in_map. */
  bool corrected() const {
    return valid && (height.branch != FdiBranch::kKept || roll.branch != FdiBranch::kKept);
  }
};

/**
 * Per scan: evaluate() decides without changing state; commit() records the pose the scan
 * finally entered the map at (normally corrected_body_in_map, or the pose of re-registering
 * from it) as the next reference and into the running average; update() does both with the
 * corrected pose.
 */
class MappingFdi {
 public:
  explicit MappingFdi(const MappingFdiParams& params = {});

  MappingFdiResult evaluate(const MappingFdiInput& input) const;
  /**
   * Records the pose the scan entered the window at and the prior of that scan (the origin of
   * the next scan's prior change). Returns false (and records nothing) for a non-finite pose or
   * a stamp not after the last.
   */
  bool commit(Time t, const Eigen::Isometry3d& accepted_body_in_map,
              const Eigen::Isometry3d& prior_body_in_map);
  /** commit with the prior in the window's frame at the accepted pose (no frame offset). */
  bool commit(Time t, const Eigen::Isometry3d& accepted_body_in_map);
  MappingFdiResult update(const MappingFdiInput& input);
  void reset();

  const MappingFdiParams& params() const { return params_; }
  size_t historySize() const { return history_.size(); }

 private:
  struct Accepted {
    Time t;
    double height_m;
    double roll_rad;
    double prior_height_m;  ///< the prior of the accepted scan (its frame may be offset)
    double prior_roll_rad;
  };
  /** The history as the decision at time t sees it (empty after a gap). */
  bool historyUsable(Time t) const;
  FdiChannel decideHeight(const MappingFdiInput& input, bool use_history, double prior_std) const;
  FdiChannel decideRoll(const MappingFdiInput& input, bool use_history, double prior_std) const;

  MappingFdiParams params_;
  std::deque<Accepted> history_;  ///< oldest first, at most average_window_scans
};

}  // namespace ins_ndt_fdie::fdie
