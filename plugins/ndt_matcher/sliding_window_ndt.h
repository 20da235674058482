/** @brief Sliding-window NDT: one voxel map per resolution; pure NDT or coarse-to-fine IDM-NDT. */
#pragma once

#include "ndt_voxel_map.h"
#include "overlapping_grids.h"
#include "p2d_ndt.h"

#include <future>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

struct SlidingWindowNdtParams {
  /** [m] IDM-NDT levels, coarse to fine (paper §2.3.3); the last one is pure NDT's. */
  std::vector<double> idm_resolutions_m = {4.0, 2.0, 1.0};
  int window_scans = 5;  ///< scans in the map (paper §2.3.2)
  int min_points_per_voxel = 6;
  double min_eigenvalue_ratio = 0.01;
  /**
   * 1, 2, 4 or 8 overlapping grids at the finest resolution (overlappingGridShifts): with more
   * than one, a converged result is polished by a Newton step on the score summed over grids
   * shifted by half a voxel (Biber's overlapping grids, Magnusson 2009 §6.2). One grid's
   * optimum moves with where its voxel faces cut the scene; the sum averages that out. Real
   * outdoor pair (bench ndt, 1 m, direct7), 1 -> 4 grids: every point in full 1.87 cm,
   * 0.077 deg -> 1.67 cm, 0.055 deg; ground points height-only 1.49 cm, 0.100 deg -> 1.19 cm,
   * 0.086 deg (0.5 and 0.75 m: similar gains; 1.5 and 2 m: none, every grid's optimum there is
   * 0.3 deg off in roll). Costs one extra map per grid and, per polish, about `grids` times one
   * single-grid iteration (bench ndt, one thread, ground height-only: 33.5 -> 58 ms). 1: off.
   */
  int overlapping_grids = 1;
  P2dNdtParams ndt;

  template <class V>
  void visit(V& v) {
    v.vector("idm_resolutions_m", idm_resolutions_m, 3);
    v.integer("window_scans", window_scans, 1, 1000);
    v.integer("min_points_per_voxel", min_points_per_voxel, 4, 1000);
    v.number("min_eigenvalue_ratio", min_eigenvalue_ratio, 1e-4, 1.0);
    v.integer("overlapping_grids", overlapping_grids, 1, 8);
    ndt.visit(v);
  }
  /** "" if valid, else a message naming the key (ranges the visitor cannot express). */
  std::string check() const;
};

/**
 * The fixed map of the last `window_scans` scans at every IDM resolution, and the two ways to
 * register a scan against it. IDM-NDT runs each level from the previous level's pose; a level
 * that fails (anything but converged / max_iterations) is skipped, and the final level's
 * status is the result's. Coarse levels stop at epsilons scaled by resolution / finest: they
 * only need to bring the pose into the next level's basin.
 */
class SlidingWindowNdt {
 public:
  explicit SlidingWindowNdt(const SlidingWindowNdtParams& params = SlidingWindowNdtParams());

  ~SlidingWindowNdt();
  SlidingWindowNdt(const SlidingWindowNdt&) = delete;  // a background update holds `this`
  SlidingWindowNdt& operator=(const SlidingWindowNdt&) = delete;

  /** Adds a scan (sensor frame, sensor->map pose) to every level; drops the oldest if full. */
  void addScan(const PointCloudXYZ& points_sensor, const Eigen::Isometry3d& sensor_to_map);
  /**
   * addScan on a background thread: returns at once, so the caller can prepare the next scan
   * (deskew, filters, selection rule) on one core while the window updates on the other.
   * Every other member waits for it first; the maps end up exactly as with addScan.
   */
  void addScanInBackground(PointCloudXYZ points_sensor, const Eigen::Isometry3d& sensor_to_map);
  /** Waits for a background addScan; @return the milliseconds waited (0 if none pending). */
  double waitForUpdate() const;
  void clear();

  /** `height_only`: per source point, see P2dNdt::align (empty: every point in full). */
  /** `unobserved_from`: see P2dNdt::align (IDM-NDT applies it at the finest level). */
  NdtResult alignPure(const PointCloudXYZ& source_sensor, const Eigen::Isometry3d& guess,
                      const std::vector<uint8_t>& height_only = {},
                      const Eigen::Isometry3d* unobserved_from = nullptr);
  NdtResult alignIdm(const PointCloudXYZ& source_sensor, const Eigen::Isometry3d& guess,
                     const std::vector<uint8_t>& height_only = {},
                     const Eigen::Isometry3d* unobserved_from = nullptr);
  NdtResult align(const PointCloudXYZ& source_sensor, const Eigen::Isometry3d& guess, bool use_idm,
                  const std::vector<uint8_t>& height_only = {},
                  const Eigen::Isometry3d* unobserved_from = nullptr) {
    return use_idm ? alignIdm(source_sensor, guess, height_only, unobserved_from)
                   : alignPure(source_sensor, guess, height_only, unobserved_from);
  }

  /** Scans in the window, counting one still being added in the background (no wait). */
  size_t scanCount() const { return scan_count_; }
  const NdtVoxelMap& finestMap() const {
    waitForUpdate();
    return maps_.back();
  }
  const std::vector<NdtVoxelMap>& maps() const {
    waitForUpdate();
    return maps_;
  }
  /** The finest level's grids shifted by half a voxel (empty with overlapping_grids 1). */
  const std::vector<NdtVoxelMap>& shiftedMaps() const {
    waitForUpdate();
    return shifted_maps_;
  }

 private:
  void addToMaps(const PointCloudXYZ& points_sensor, const Eigen::Isometry3d& sensor_to_map);
  /** Polishes a converged finest-level result on the overlapping grids (if any). */
  void polish(const PointCloudXYZ& source_sensor, NdtResult* result);

  SlidingWindowNdtParams params_;
  std::vector<Eigen::Vector3d> shifts_;    // of shifted_maps_, map frame
  std::vector<NdtVoxelMap> shifted_maps_;  // the finest level's map points + shifts_
  std::vector<NdtVoxelMap> maps_;          // coarse -> fine
  std::vector<P2dNdt> matchers_;           // one per level (level-scaled epsilons)
  size_t scan_count_ = 0;                  // as maps_.back().scanCount() once updates are done
  mutable std::future<void> pending_;      // a background addScan
};

}  // namespace ins_ndt_fdie
