/** @brief `bench fdie`: the statistics of one pipeline run on one simulated drive (one seed). */
#pragma once

#include <ins_ndt_fdie/evaluation.h>
#include <ins_ndt_fdie/types.h>

#include <Eigen/Geometry>

#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace ins_ndt_fdie::bench {

/** A scan of a matcher with the truth body pose at its time (the simulator's frame). */
struct TruthScan {
  ScanMatch match;
  Eigen::Isometry3d truth_body = Eigen::Isometry3d::Identity();
  std::string segment;
};

/** Tables 4-6 statistics (E, N, U, Along, Cross, 2D, 3D) of one solution on one set of epochs. */
using ComponentStats = std::array<ErrorStatistics, kErrorComponentCount>;

/** NEES of a covariance against the truth error over a set of scans. */
struct NeesStats {
  size_t count = 0;
  int dof = 0;
  double mean = 0.0;
  double band_low = 0.0, band_high = 0.0;  ///< two-sided 95 % band of the mean (chi2_{N dof}/N)
  double above_975 = 0.0;                  ///< share of scans above chi2_dof(0.975)
  bool inBand() const { return count > 0 && mean >= band_low && mean <= band_high; }
};

/** The FDE's decisions of one arbitrator over one drive. */
struct FdeStats {
  size_t scans = 0, accepted = 0, chose_ndt = 0, chose_ins = 0, chose_none = 0;
  /** Accepted (not excluded) scans whose NDT position error exceeds 3 sigma of its covariance
   *  (3-dof NEES above chi2_3(0.9973)). */
  size_t false_accepts = 0;
  std::map<std::string, size_t> reasons;
  std::map<std::string, std::pair<size_t, size_t>> accepted_by_segment;  ///< accepted, scans
};

/** One matcher's scans: FDI branches, the NEES of both covariances. */
struct MatcherStats {
  std::string name;
  size_t scans = 0, converged = 0;
  std::map<std::string, size_t> fdi_branches;  ///< "height.<branch>", "roll.<branch>"
  NeesStats pose_nees;                         ///< ScanMatch::covariance, position (3 dof)
  std::map<std::string, NeesStats> pose_nees_by_segment;
  NeesStats relative_nees;  ///< registration_covariance vs scan-to-scan translation error
  /** std multiplier that makes relative_nees' mean equal its dof (sqrt(mean / dof)). */
  double relative_scale = 0.0;
  double relative_error_median_m = 0.0;  ///< scan-to-scan translation error
};

struct SolutionStats {
  std::string name;
  ComponentStats all;
  std::map<std::string, ComponentStats> by_segment;
  /** The solution's own position covariance against its error (filters publish one):
   *  3-dof NEES, and the 2-dof NEES of the horizontal block; count 0 when it has none. */
  NeesStats position_nees, horizontal_nees;
  std::map<std::string, NeesStats> position_nees_by_segment;
};

/** Everything measured on one drive by one pipeline. */
struct RunStats {
  std::string pipeline, scenario, baseline;
  int seed = 0;
  double drive_s = 0.0, wall_s = 0.0;
  std::vector<SolutionStats> solutions;
  std::vector<MatcherStats> matchers;
  std::map<std::string, FdeStats> fde;  ///< by solution name
  const SolutionStats* solution(const std::string& name) const;
};

/** Solution errors against the truth, overall and per segment label (labels by epoch time). */
SolutionStats solutionStats(const SolutionEvaluation& evaluation,
                            const std::vector<std::string>& epoch_segments);

/** NEES of covariance (3x3 or 2x2 block) against errors (rows); the 95 % band of its mean. */
NeesStats neesOf(const std::vector<double>& nees, int dof);

/**
 * Fills stats' position NEES from the solution's states (NavState::covariance, ENU) and its
 * errors by epoch time (estimate - truth); states without a known covariance are left out.
 * segment_at labels an epoch time.
 */
void addPositionNees(SolutionStats& stats, const std::vector<NavSolution>& states,
                     const std::map<double, Eigen::Vector3d>& position_error_enu,
                     const std::function<std::string(double)>& segment_at);

/**
 * A matcher's scan statistics. `position_error_enu` maps a scan time to its position error
 * (estimate - truth, map ENU) where the evaluation had one.
 */
MatcherStats matcherStats(const std::string& name, const std::vector<TruthScan>& scans,
                          const std::map<double, Eigen::Vector3d>& position_error_enu);

/** The FDE's decisions against its matcher's errors (the decision times are scan times). */
FdeStats fdeStats(const std::vector<FdieDecision>& decisions, const std::vector<TruthScan>& scans,
                  const std::map<double, Eigen::Vector3d>& position_error_enu);

}  // namespace ins_ndt_fdie::bench
