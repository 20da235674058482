/** @brief Unit tests of the NDT voxel map: moments, clamping, window, coarse levels, bad points. */
#include "ndt_test_support.h"

#include <gtest/gtest.h>

namespace ins_ndt_fdie {
namespace {

using namespace test_scenes;
using namespace ndt_test;

TEST(NdtVoxelMapTest, MeanAndCovarianceMatchDirectComputationFarFromOrigin) {
  // 2 km from the datum: integer sums relative to the voxel keep full precision.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.1, 0.9);
  const Eigen::Vector3d corner(2000.0, -1500.0, 40.0);
  PointCloudXYZ points;
  for (int i = 0; i < 200; ++i)
    points.push_back((corner + Eigen::Vector3d(u(rng), u(rng) * 0.8, u(rng) * 0.6)).cast<float>());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p.cast<double>();
  mean /= points.size();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points)
    cov += (p.cast<double>() - mean) * (p.cast<double>() - mean).transpose();
  cov /= points.size() - 1.0;  // eq. 16

  const auto voxels = mapOf(points).snapshot();
  ASSERT_EQ(voxels.size(), 1u);
  ASSERT_TRUE(voxels[0].usable);
  EXPECT_LT((voxels[0].gaussian.mean_m - mean).norm(), 1e-5);  // quantum 15 um, averaged
  EXPECT_LT((voxels[0].covariance_m2 - cov).norm(), 1e-6);     // well conditioned: no clamp
  EXPECT_LT((voxels[0].gaussian.inverse_covariance * cov - Eigen::Matrix3d::Identity()).norm(),
            1e-4);
}

TEST(NdtVoxelMapTest, PlanarVoxelEigenvaluesAreClamped) {
  PointCloudXYZ points;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) points.emplace_back(0.05f + 0.09f * i, 0.05f + 0.09f * j, 0.5f);
  const auto voxels = mapOf(points).snapshot();
  ASSERT_EQ(voxels.size(), 1u);
  ASSERT_TRUE(voxels[0].usable);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(voxels[0].covariance_m2);
  EXPECT_NEAR(solver.eigenvalues()(0), 0.01 * solver.eigenvalues()(2), 1e-9);
  EXPECT_TRUE(voxels[0].gaussian.inverse_covariance.allFinite());
  EXPECT_LT((voxels[0].gaussian.inverse_covariance * voxels[0].covariance_m2 -
             Eigen::Matrix3d::Identity())
                .norm(),
            1e-9);
}

TEST(NdtVoxelMapTest, VoxelsBelowMinPointsOrDegenerateAreUnusable) {
  PointCloudXYZ points;
  for (int i = 0; i < 5; ++i)
    points.emplace_back(0.1f * i + 0.1f, 0.2f * (i % 2) + 0.1f, 0.03f * i + 0.1f);
  EXPECT_EQ(mapOf(points).usableVoxelCount(), 0u);  // 5 < min_points_per_voxel (6)
  points.emplace_back(0.7f, 0.5f, 0.2f);
  EXPECT_EQ(mapOf(points).usableVoxelCount(), 1u);
  const PointCloudXYZ repeated(20, Eigen::Vector3f(0.5f, 0.5f, 0.5f));
  EXPECT_EQ(mapOf(repeated).usableVoxelCount(), 0u);  // no shape: covariance is zero
}

TEST(NdtVoxelMapTest, IncrementalWindowEqualsRebuiltFromRemainingScans) {
  NdtVoxelMapParams params;
  params.window_scans = 3;
  NdtVoxelMap incremental(params);
  std::vector<PointCloudXYZ> scans;
  std::vector<Eigen::Isometry3d> poses;
  for (int k = 0; k < 7; ++k) {
    poses.push_back(makePose(0.7 * k, 0.2 * k, 0.01 * k, 0.1 * k, -0.1 * k, 2.0 * k));
    scans.push_back(transformed(makeYard(100 + k, 0.5), poses.back().inverse()));
    incremental.addScan(scans.back(), poses.back());
  }
  EXPECT_EQ(incremental.scanCount(), 3u);
  NdtVoxelMap rebuilt(params);
  for (int k = 4; k < 7; ++k) rebuilt.addScan(scans[k], poses[k]);

  const auto a = incremental.snapshot(), b = rebuilt.snapshot();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(incremental.usableVoxelCount(), rebuilt.usableVoxelCount());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].key, b[i].key);
    ASSERT_TRUE(a[i].sums == b[i].sums) << "voxel " << i;  // exact integers
    ASSERT_EQ(a[i].usable, b[i].usable);
    ASSERT_EQ(a[i].gaussian.mean_m, b[i].gaussian.mean_m);  // bitwise
    ASSERT_EQ(a[i].gaussian.inverse_covariance, b[i].gaussian.inverse_covariance);
  }
  while (incremental.removeOldestScan()) {
  }
  EXPECT_EQ(incremental.voxelCount(), 0u);
  EXPECT_EQ(incremental.usableVoxelCount(), 0u);
}

TEST(NdtVoxelMapTest, CoarseLevelsFromFineVoxelSumsEqualLevelsFromThePoints) {
  // The IDM window's 2 m and 4 m levels are merged from the 1 m level's sums: bit-exact
  // the maps built from the points, over a sliding window (add and drop) at negative and
  // positive coordinates.
  NdtVoxelMapParams fine_params;
  fine_params.window_scans = 3;
  NdtVoxelMap fine(fine_params);
  for (double coarse_m : {2.0, 4.0}) {
    NdtVoxelMapParams coarse_params = fine_params;
    coarse_params.resolution_m = coarse_m;
    NdtVoxelMap from_sums(coarse_params), from_points(coarse_params);
    fine.clear();
    ASSERT_TRUE(from_sums.canCoarsen(fine));
    for (int k = 0; k < 6; ++k) {
      const Eigen::Isometry3d pose =
          makePose(-7.3 + 1.1 * k, 3.2 - 0.9 * k, 0.05 * k, 0.1 * k, -0.1 * k, 20.0 * k);
      const PointCloudXYZ scan = transformed(makeYard(200 + k, 0.5), pose.inverse());
      fine.addScan(scan, pose);
      EXPECT_EQ(from_sums.addNewestScanOf(fine), from_points.addScan(scan, pose));
    }
    const auto a = from_sums.snapshot(), b = from_points.snapshot();
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 10u);
    for (size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].key, b[i].key);
      ASSERT_TRUE(a[i].sums == b[i].sums) << coarse_m << " m voxel " << i;
      ASSERT_EQ(a[i].gaussian.inverse_covariance, b[i].gaussian.inverse_covariance);
    }
  }
  NdtVoxelMapParams odd = fine_params;
  odd.resolution_m = 1.5;  // not a whole number of 1 m voxels
  EXPECT_FALSE(NdtVoxelMap(odd).canCoarsen(fine));
  NdtVoxelMapParams fine_03 = fine_params;
  fine_03.resolution_m = 0.3;  // 0.6 m = 2 x 0.3 m, but 0.3 m is not whole 2^-16 m quanta
  odd.resolution_m = 0.6;
  EXPECT_FALSE(NdtVoxelMap(odd).canCoarsen(NdtVoxelMap(fine_03)));
  EXPECT_THROW(NdtVoxelMap(odd).addNewestScanOf(NdtVoxelMap(fine_03)), std::invalid_argument);
}

TEST(NdtVoxelMapTest, NeighbourModesVisitOneSevenOrTwentySevenVoxels) {
  PointCloudXYZ points;  // a 3 x 3 x 3 block of voxels, each with a 3D blob of points
  SurfaceSampler sampler(5, 0.0);
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        sampler.blob(Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5), 0.3, 20, &points);
  const NdtVoxelMap map = mapOf(points);
  const VoxelGaussian* found[27];
  const Eigen::Vector3d center(0.5, 0.5, 0.5);
  EXPECT_EQ(map.neighbours(center, NeighbourMode::kDirect1, found), 1);
  EXPECT_LT((found[0]->mean_m - center).norm(), 0.1);  // own voxel first
  EXPECT_EQ(map.neighbours(center, NeighbourMode::kDirect7, found), 7);
  EXPECT_EQ(map.neighbours(center, NeighbourMode::kDirect27, found), 27);
  EXPECT_EQ(map.neighbours(Eigen::Vector3d(50, 0, 0), NeighbourMode::kDirect27, found), 0);
  EXPECT_EQ(map.neighbours(Eigen::Vector3d(NAN, 0, 0), NeighbourMode::kDirect7, found), 0);
}

TEST(NdtVoxelMapTest, NonFiniteAndOutOfRangePointsAreSkippedAndCounted) {
  PointCloudXYZ points = makeYard(1, 0.3);
  const size_t valid = points.size();
  points.emplace_back(NAN, 0.f, 0.f);
  points.emplace_back(0.f, INFINITY, 0.f);
  points.emplace_back(3e9f, 0.f, 0.f);
  NdtVoxelMap map;
  EXPECT_EQ(map.addScan(points, kIdentity), valid);
  EXPECT_EQ(map.skippedPointCount(), 3u);
}
}  // namespace
}  // namespace ins_ndt_fdie
