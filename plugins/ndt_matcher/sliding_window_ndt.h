/** @brief Sliding-window NDT: one voxel map per resolution; pure NDT or coarse-to-fine IDM-NDT. */
#pragma once

#include "ndt_voxel_map.h"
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
  P2dNdtParams ndt;

  template <class V>
  void visit(V& v) {
    v.vector("idm_resolutions_m", idm_resolutions_m, 3);
    v.integer("window_scans", window_scans, 1, 1000);
    v.integer("min_points_per_voxel", min_points_per_voxel, 4, 1000);
    v.number("min_eigenvalue_ratio", min_eigenvalue_ratio, 1e-4, 1.0);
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
  NdtResult align(const PointCloudXYZ& source_sensor, const Eigen::Isometry3d& guess,
                  bool use_idm, const std::vector<uint8_t>& height_only = {},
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

 private:
  void addToMaps(const PointCloudXYZ& points_sensor, const Eigen::Isometry3d& sensor_to_map);

  SlidingWindowNdtParams params_;
  std::vector<NdtVoxelMap> maps_;  // coarse -> fine
  std::vector<P2dNdt> matchers_;   // one per level (level-scaled epsilons)
  size_t scan_count_ = 0;          // as maps_.back().scanCount() once updates are done
  mutable std::future<void> pending_;  // a background addScan
};

}  // namespace ins_ndt_fdie
