/** @brief NDT voxel map of exact integer point sums: a sliding window of scans, added and removed.
 */
#pragma once

#include "voxel_hash.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

struct NdtVoxelMapParams {
  double resolution_m = 1.0;  ///< [m] voxel edge length
  /**
   * Voxels with fewer points are unusable. 3D covariance needs >= 4 points to be full rank;
   * 6 is PCL's VoxelGridCovariance default, so the PCL baseline and we drop the same voxels.
   */
  int min_points_per_voxel = 6;
  /** Eigenvalues are clamped to >= ratio * largest (Magnusson 2009 / PCL use 0.01). */
  double min_eigenvalue_ratio = 0.01;
  int window_scans = 5;  ///< the last N scans form the map (paper §2.3.2); 0: never drop

  template <class V>
  void visit(V& v) {
    v.number("resolution_m", resolution_m, 0.05, 16.0);
    v.integer("min_points_per_voxel", min_points_per_voxel, 4, 1000);
    v.number("min_eigenvalue_ratio", min_eigenvalue_ratio, 1e-4, 1.0);
    v.integer("window_scans", window_scans, 0, 1000);
  }
};

/**
 * Exact sums of one voxel's points, in integer quanta of 2^-16 m relative to the voxel's
 * lower corner. Integers make add-then-remove bit-exact and order-independent (doubles would
 * leave rounding residue), and local coordinates keep the covariance free of the cancellation
 * that large map coordinates (km from the datum) would cause. Bounds: |q| <= 16 m * 2^16 = 2^20,
 * q^2 <= 2^40, so the int64 sums hold > 2^22 points per voxel.
 */
struct VoxelSums {
  int64_t count = 0;
  std::array<int64_t, 3> sum{};          ///< sum of q
  std::array<int64_t, 6> sum_squares{};  ///< sum of q q^T: xx xy xz yy yz zz

  void add(const VoxelSums& other, int sign);
  bool operator==(const VoxelSums& other) const {
    return count == other.count && sum == other.sum && sum_squares == other.sum_squares;
  }
};

/** The Gaussian of a usable voxel (eq. 15-16), with its regularised inverse covariance. */
struct VoxelGaussian {
  Eigen::Vector3d mean_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inverse_covariance = Eigen::Matrix3d::Zero();  ///< [1/m^2], regularised
};

/** Which voxels around a point's own voxel take part in its score (Autoware's DIRECT1/7/27). */
enum class NeighbourMode { kDirect1 = 1, kDirect7 = 7, kDirect27 = 27 };

/** "direct1" | "direct7" | "direct27" -> mode; anything else -> kDirect7. */
NeighbourMode neighbourModeFromName(const std::string& name);

/** A voxel's content, for comparing maps (incremental vs rebuilt) in tests and tools. */
struct VoxelSnapshot {
  uint64_t key = 0;
  VoxelSums sums;
  bool usable = false;
  VoxelGaussian gaussian;
  Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Zero();  ///< regularised (eigenvalue clamp)
};

/**
 * Hash map of voxel statistics over a sliding window of scans. Each scan is first aggregated
 * into its own per-voxel sums; adding the scan adds them, dropping it subtracts exactly the
 * same integers, so the map always equals one rebuilt from the scans in the window.
 * The Gaussian (mean, regularised covariance and inverse) of a voxel is recomputed only when
 * its sums changed, once at the end of each add/remove call, so queries never recompute and
 * the map is always ready for (multi-threaded, read-only) registration.
 */
class NdtVoxelMap {
 public:
  explicit NdtVoxelMap(const NdtVoxelMapParams& params = NdtVoxelMapParams());

  const NdtVoxelMapParams& params() const { return params_; }
  double resolution() const { return params_.resolution_m; }

  /**
   * Adds a scan (sensor-frame points and the sensor->map pose); drops the oldest scan when
   * the window is full. Non-finite and out-of-range points are skipped and counted.
   * @return the number of points inserted.
   */
  size_t addScan(const PointCloudXYZ& points_sensor, const Eigen::Isometry3d& sensor_to_map);
  /**
   * True if this map's voxels are whole blocks of `finer`'s (integer resolution ratio) and a
   * finer voxel's edge is a whole number of sum quanta: then addNewestScanOf(finer) is exact.
   */
  bool canCoarsen(const NdtVoxelMap& finer) const;
  /**
   * Adds `finer`'s newest scan by merging its per-voxel sums into this map's voxels (shifted
   * to the coarse corners in integers): the very sums addScan would give for the scan's
   * points, for the cost of a pass over voxels instead of points. Drops the oldest scan when
   * full, as addScan. Requires canCoarsen(finer). @return the number of points inserted.
   */
  size_t addNewestScanOf(const NdtVoxelMap& finer);
  /** Subtracts the oldest scan's exact contribution; false if the window is empty. */
  bool removeOldestScan();
  void clear();

  size_t scanCount() const { return scans_.size(); }
  /** Changes with every add, remove and clear, unique over all maps (for look-up caches). */
  uint64_t version() const { return version_; }
  size_t voxelCount() const { return voxels_.size() - empty_voxels_; }
  size_t usableVoxelCount() const { return usable_voxels_; }
  size_t skippedPointCount() const { return skipped_points_; }

  /** Key of the voxel holding `point_map`; false if non-finite or at the edge of the range. */
  bool keyOf(const Eigen::Vector3d& point_map, uint64_t* key) const;
  /**
   * Fills `out` with the usable Gaussians of voxel `key` and its neighbours (own voxel first,
   * then a fixed offset order, so sums over them are reproducible). @return how many.
   */
  int neighboursOfKey(uint64_t key, NeighbourMode mode, const VoxelGaussian* out[27]) const;
  int neighbours(const Eigen::Vector3d& point_map, NeighbourMode mode,
                 const VoxelGaussian* out[27]) const {
    uint64_t key = 0;
    return keyOf(point_map, &key) ? neighboursOfKey(key, mode, out) : 0;
  }

  /** Every non-empty voxel, sorted by key. */
  std::vector<VoxelSnapshot> snapshot() const;

 private:
  struct alignas(64) Voxel {  // the hot loop reads `usable` and `gaussian`: 2 cache lines
    bool usable = false;
    bool dirty = false;
    VoxelGaussian gaussian;
    uint64_t key = 0;
    VoxelSums sums;
    Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Zero();
  };
  struct ScanContribution {
    std::vector<uint64_t> keys;
    std::vector<VoxelSums> sums;
    size_t skipped_points = 0;  // non-finite or out of the key range
  };

  void aggregateScan(const PointCloudXYZ& points_sensor, const Eigen::Isometry3d& sensor_to_map,
                     ScanContribution* scan);
  void coarsenContribution(const ScanContribution& fine, double fine_resolution_m,
                           ScanContribution* scan);
  size_t addContribution();  // of scans_.back(), then window, Gaussians, compaction
  /** The sums of voxel `key` in `scan` (added if new; scratch_index_ maps keys to them). */
  VoxelSums& sumsOfKey(uint64_t key, ScanContribution* scan);
  void applyContribution(const ScanContribution& scan, int sign);
  void markDirty(int32_t voxel_index);
  void updateDirtyGaussians();
  void updateGaussian(Voxel* voxel);
  void compactIfSparse();

  NdtVoxelMapParams params_;
  double inverse_resolution_;
  VoxelHashIndex index_;
  std::vector<Voxel> voxels_;
  std::vector<int32_t> dirty_voxels_;
  std::deque<ScanContribution> scans_;
  VoxelHashIndex scratch_index_;  // reused by aggregateScan: no per-scan table allocation
  uint64_t version_ = 0;
  size_t empty_voxels_ = 0;
  size_t usable_voxels_ = 0;
  size_t skipped_points_ = 0;
};

}  // namespace ins_ndt_fdie
