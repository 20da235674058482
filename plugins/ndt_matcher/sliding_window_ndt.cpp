/** @brief SlidingWindowNdt: per-resolution window maps, pure NDT and IDM-NDT registration. */
#include "sliding_window_ndt.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace ins_ndt_fdie {

std::string SlidingWindowNdtParams::check() const {
  if (idm_resolutions_m.empty()) return "idm_resolutions_m: needs at least one resolution";
  for (size_t i = 0; i < idm_resolutions_m.size(); ++i) {
    const double r = idm_resolutions_m[i];
    if (!(r >= 0.05 && r <= 16.0)) return "idm_resolutions_m: each must be in [0.05, 16] m";
    if (i > 0 && !(r < idm_resolutions_m[i - 1])) {
      return "idm_resolutions_m: must decrease (coarse to fine)";
    }
  }
  if (overlappingGridShifts(overlapping_grids, 1.0).empty()) {
    return "overlapping_grids: must be 1, 2, 4 or 8";
  }
  return "";
}

SlidingWindowNdt::SlidingWindowNdt(const SlidingWindowNdtParams& params) : params_(params) {
  const double finest = params.idm_resolutions_m.back();
  for (double resolution : params.idm_resolutions_m) {
    NdtVoxelMapParams map_params;
    map_params.resolution_m = resolution;
    map_params.window_scans = params.window_scans;
    map_params.min_points_per_voxel = params.min_points_per_voxel;
    map_params.min_eigenvalue_ratio = params.min_eigenvalue_ratio;
    maps_.emplace_back(map_params);
    P2dNdtParams level = params.ndt;
    level.translation_epsilon_m *= resolution / finest;
    level.rotation_epsilon_rad *= resolution / finest;
    if (resolution != finest) level.min_nvtl = 0.0;  // NVTL scales with resolution
    matchers_.emplace_back(level);
  }
  const std::vector<Eigen::Vector3d> shifts =
      overlappingGridShifts(params.overlapping_grids, finest);
  for (size_t grid = 1; grid < shifts.size(); ++grid) {  // grid 0 is maps_.back()
    shifts_.push_back(shifts[grid]);
    shifted_maps_.emplace_back(maps_.back().params());
  }
}

SlidingWindowNdt::~SlidingWindowNdt() { waitForUpdate(); }

double SlidingWindowNdt::waitForUpdate() const {
  if (!pending_.valid()) return 0.0;
  const auto start = std::chrono::steady_clock::now();
  pending_.get();  // rethrows what the update threw
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

void SlidingWindowNdt::addScanInBackground(PointCloudXYZ points_sensor,
                                           const Eigen::Isometry3d& sensor_to_map) {
  waitForUpdate();
  const size_t window = static_cast<size_t>(params_.window_scans);
  scan_count_ = std::min(scan_count_ + 1, window > 0 ? window : scan_count_ + 1);
  pending_ = std::async(std::launch::async, [this, points = std::move(points_sensor),
                                             sensor_to_map] { addToMaps(points, sensor_to_map); });
}

void SlidingWindowNdt::addScan(const PointCloudXYZ& points_sensor,
                               const Eigen::Isometry3d& sensor_to_map) {
  waitForUpdate();
  const size_t window = static_cast<size_t>(params_.window_scans);
  scan_count_ = std::min(scan_count_ + 1, window > 0 ? window : scan_count_ + 1);
  addToMaps(points_sensor, sensor_to_map);
}

void SlidingWindowNdt::addToMaps(const PointCloudXYZ& points_sensor,
                                 const Eigen::Isometry3d& sensor_to_map) {
  // The finest level from the points; each coarser one from its voxel sums when the grids
  // nest (4, 2, 1 m), which is exact and per voxel (a tenth of the finest's cost), else from
  // the points as well.
  const int finest = static_cast<int>(maps_.size()) - 1;
  maps_[finest].addScan(points_sensor, sensor_to_map);
  for (int level = finest - 1; level >= 0; --level) {
    if (maps_[level].canCoarsen(maps_[finest])) {
      maps_[level].addNewestScanOf(maps_[finest]);
    } else {
      maps_[level].addScan(points_sensor, sensor_to_map);
    }
  }
  for (size_t grid = 0; grid < shifted_maps_.size(); ++grid) {
    shifted_maps_[grid].addScan(points_sensor, Eigen::Translation3d(shifts_[grid]) * sensor_to_map);
  }
}

void SlidingWindowNdt::clear() {
  waitForUpdate();
  scan_count_ = 0;
  for (NdtVoxelMap& map : maps_) map.clear();
  for (NdtVoxelMap& map : shifted_maps_) map.clear();
}

void SlidingWindowNdt::polish(const PointCloudXYZ& source_sensor, NdtResult* result) {
  if (shifted_maps_.empty() || !result->converged) return;
  const auto start = std::chrono::steady_clock::now();
  std::vector<ShiftedGrid> grids{{&maps_.back(), Eigen::Vector3d::Zero()}};
  for (size_t grid = 0; grid < shifted_maps_.size(); ++grid) {
    grids.push_back({&shifted_maps_[grid], shifts_[grid]});
  }
  double sum_squared_range = 0.0;  // the rotation scale of the Newton system, as in P2dNdt
  int finite = 0;
  for (const Eigen::Vector3f& p : source_sensor) {
    if (!p.allFinite()) continue;
    sum_squared_range += p.cast<double>().squaredNorm();
    ++finite;
  }
  const double rms_range_m = finite > 0 ? std::sqrt(sum_squared_range / finite) : 1.0;
  result->overlap_iterations =
      polishOnOverlappingGrids(matchers_.back(), grids, rms_range_m, OverlapPolishParams(), result);
  result->time_ms +=
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

NdtResult SlidingWindowNdt::alignPure(const PointCloudXYZ& source_sensor,
                                      const Eigen::Isometry3d& guess,
                                      const std::vector<uint8_t>& height_only,
                                      const Eigen::Isometry3d* unobserved_from) {
  waitForUpdate();
  NdtResult result =
      matchers_.back().align(maps_.back(), source_sensor, guess, height_only, unobserved_from);
  polish(source_sensor, &result);
  return result;
}

NdtResult SlidingWindowNdt::alignIdm(const PointCloudXYZ& source_sensor,
                                     const Eigen::Isometry3d& guess,
                                     const std::vector<uint8_t>& height_only,
                                     const Eigen::Isometry3d* unobserved_from) {
  waitForUpdate();
  const auto start = std::chrono::steady_clock::now();
  Eigen::Isometry3d pose = guess;
  NdtResult result;
  std::vector<NdtLevelSummary> levels;
  int iterations = 0;
  for (size_t level = 0; level < maps_.size(); ++level) {
    const bool finest = level + 1 == maps_.size();
    result = matchers_[level].align(maps_[level], source_sensor, pose, height_only,
                                    finest ? unobserved_from : nullptr);
    levels.push_back(result.levels.front());
    iterations += result.iterations;
    // A failed coarse level says nothing reliable about the pose: the next one starts as before.
    if (result.reason == "converged" || result.reason == "max_iterations") pose = result.pose;
    if (result.reason == "too_few_points") break;  // the same at every level
  }
  polish(source_sensor, &result);  // the finest level ran last (too_few_points: not converged)
  result.levels = levels;
  result.iterations = iterations;
  result.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace ins_ndt_fdie
