/** @brief Shared fixtures of the NDT matcher core tests: the headers and a one-scan voxel map. */
#pragma once

// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's 6x6 SelfAdjointEigenSolver;
// it is raised where Eigen/Core is included, so it is silenced for this file.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <chunk_pool.h>
#include <ndt_voxel_map.h>
#include <p2d_ndt.h>
#include <scan_analysis.h>
#include <sliding_window_ndt.h>
#include <voxel_filter.h>
#include "ndt_test_scenes.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <atomic>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <thread>

namespace ins_ndt_fdie::ndt_test {

const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();

inline NdtVoxelMap mapOf(const PointCloudXYZ& points, double resolution_m = 1.0, int window = 5) {
  NdtVoxelMapParams params;
  params.resolution_m = resolution_m;
  params.window_scans = window;
  NdtVoxelMap map(params);
  map.addScan(points, kIdentity);
  return map;
}

}  // namespace ins_ndt_fdie::ndt_test
