/** @brief Unit tests of the NDT matcher core: voxel map, P2D-NDT, IDM-NDT, the selection rule. */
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
#include <random>
#include <thread>
#include <numeric>

namespace ins_ndt_fdie {
namespace {

using namespace test_scenes;

const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();

NdtVoxelMap mapOf(const PointCloudXYZ& points, double resolution_m = 1.0, int window = 5) {
  NdtVoxelMapParams params;
  params.resolution_m = resolution_m;
  params.window_scans = window;
  NdtVoxelMap map(params);
  map.addScan(points, kIdentity);
  return map;
}

// ------------------------------------------------------------------------------------------
// NdtVoxelMap
// ------------------------------------------------------------------------------------------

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
      const Eigen::Isometry3d pose = makePose(-7.3 + 1.1 * k, 3.2 - 0.9 * k, 0.05 * k, 0.1 * k,
                                              -0.1 * k, 20.0 * k);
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

// ------------------------------------------------------------------------------------------
// P2dNdt
// ------------------------------------------------------------------------------------------

class P2dNdtTest : public ::testing::Test {
 protected:
  // Map and scan sample the same yard independently: no point is shared with the map.
  PointCloudXYZ map_points_ = makeYard(1);
  Eigen::Isometry3d truth_ = makePose(0.35, -0.25, 0.08, 0.8, -0.6, 4.0);  // sensor -> map
  PointCloudXYZ scan_ = transformed(makeYard(2), truth_.inverse());
  NdtVoxelMap map_ = mapOf(map_points_);
};

TEST_F(P2dNdtTest, ForwardRegistrationRecoversTransform) {
  P2dNdt ndt;
  const NdtResult r = ndt.align(map_, scan_, kIdentity);
  EXPECT_TRUE(r.converged) << r.reason << ": " << r.detail;
  EXPECT_EQ(r.reason, "converged");
  EXPECT_LT(translationError(r.pose, truth_), 0.01);  // 1 cm
  EXPECT_LT(rotationErrorDeg(r.pose, truth_), 0.05);  // 0.05 deg
  EXPECT_GT(r.iterations, 1);   // a real optimisation, not pcl's "stop after one step"
  EXPECT_LT(r.iterations, 30);  // direct7 creeps on this sparse yard (~25); real scans need ~5
  EXPECT_GT(r.overlap_ratio, 0.9);
  EXPECT_GT(r.nvtl, 0.0);
  EXPECT_GT(r.time_ms, 0.0);
}

TEST_F(P2dNdtTest, InverseRegistrationRecoversInverseTransform) {
  const NdtVoxelMap scan_map = mapOf(scan_);
  P2dNdt ndt;
  const NdtResult r = ndt.align(scan_map, map_points_, kIdentity);
  EXPECT_TRUE(r.converged) << r.reason << ": " << r.detail;
  EXPECT_LT(translationError(r.pose, truth_.inverse()), 0.01);
  EXPECT_LT(rotationErrorDeg(r.pose, truth_.inverse()), 0.05);
}

TEST_F(P2dNdtTest, AllNeighbourModesConverge) {
  for (const char* mode : {"direct1", "direct7", "direct27"}) {
    P2dNdtParams params;
    params.neighbour_search = mode;
    P2dNdt ndt(params);
    // direct1 has the narrowest basin (one voxel per point): start 10 cm and 0.5 deg off.
    const NdtResult r = ndt.align(map_, scan_, truth_ * makePose(0.1, -0.05, 0, 0, 0, 0.5));
    EXPECT_TRUE(r.converged) << mode << " " << r.reason;
    EXPECT_LT(translationError(r.pose, truth_), 0.015) << mode;
    EXPECT_LT(rotationErrorDeg(r.pose, truth_), 0.1) << mode;
  }
}

TEST_F(P2dNdtTest, GradientAndHessianMatchNumericDifferentiation) {
  // With the neighbour voxels kept fixed the score is smooth (no point changes voxels), so
  // central differences converge; this is also the function the line search sees.
  P2dNdt ndt;
  ndt.setSource(scan_);
  const Eigen::Isometry3d pose = truth_ * makePose(0.12, -0.08, 0.05, 0.5, 0.3, -1.0);
  const Eigen::Vector3d center = pose.translation() + Eigen::Vector3d(0.3, -0.2, 0.1);
  const NdtDerivatives d = ndt.evaluateAndKeepNeighbours(map_, pose, center, true);
  const NdtDerivatives fresh = ndt.evaluate(map_, pose, center, true);
  EXPECT_EQ(d.score, fresh.score);  // same neighbours at the pose they were looked up at
  EXPECT_EQ(d.hessian, fresh.hessian);
  auto score = [&](const Vector6d& delta) {
    return ndt.evaluateWithKeptNeighbours(applyIncrement(pose, delta, center), center, false).score;
  };
  // Rotations move points 20 m away: small steps.
  expectDerivativesMatchNumeric(score, d.gradient, d.hessian, 1e-6, 1e-5);
  EXPECT_LT((d.hessian - d.hessian.transpose()).norm(), 1e-12 * d.hessian.norm());
}

TEST_F(P2dNdtTest, ReassociatedDerivativesEqualAFreshEvaluation) {
  // After an accepted full Newton step the kept neighbours are refreshed by re-summing only
  // the points that changed voxels: the result must be the fresh evaluation at that pose.
  P2dNdt ndt;
  ndt.setSource(scan_);
  const Eigen::Isometry3d start = truth_ * makePose(0.3, -0.2, 0.05, 0.5, 0.3, -2.0);
  const Eigen::Vector3d center = start.translation();
  ndt.evaluateAndKeepNeighbours(map_, start, center, true);
  const Eigen::Isometry3d moved = truth_ * makePose(-0.1, 0.15, 0.0, 0.0, 0.2, 1.0);
  const NdtDerivatives kept = ndt.evaluateWithKeptNeighbours(moved, center, true);
  const NdtDerivatives fresh = ndt.evaluate(map_, moved, center, true);
  ASSERT_GT(std::abs(kept.score - fresh.score), 1e-3 * std::abs(fresh.score))
      << "the move must change some points' voxels, or the test shows nothing";
  const NdtDerivatives re = ndt.reassociateKeptNeighbours(moved, center, kept);
  EXPECT_NEAR(re.score, fresh.score, 1e-9 * std::abs(fresh.score));
  EXPECT_LT((re.gradient - fresh.gradient).norm(), 1e-9 * fresh.gradient.norm());
  EXPECT_LT((re.hessian - fresh.hessian).norm(), 1e-9 * fresh.hessian.norm());
  EXPECT_NEAR(re.best_likelihood_sum, fresh.best_likelihood_sum, 1e-9 * fresh.best_likelihood_sum);
  EXPECT_EQ(re.matched_points, fresh.matched_points);
  // The refreshed neighbours are kept: evaluating with them again gives the same numbers.
  const NdtDerivatives again = ndt.evaluateWithKeptNeighbours(moved, center, true);
  EXPECT_NEAR(again.score, fresh.score, 1e-9 * std::abs(fresh.score));
}

TEST(P2dNdtUnobservedTest, UnobservedDirectionsTakeTheAnchorAndObservedOnesTheScan) {
  // A corridor (floor and two walls along x) observes y, z, roll, pitch and yaw but not x.
  // Started 0.3 m off in x and 0.15 m in y, the scan fixes y; x stays at the guess, or with
  // unobserved_from takes the anchor's x (0.5 m) while y still comes from the scan.
  const auto corridor = [](uint32_t seed, double half_length_m) {
    SurfaceSampler s(seed, 0.01);
    PointCloudXYZ pts;
    const double x0 = -half_length_m, length = 2 * half_length_m;
    s.rectangle({x0, -3, -1.8}, {length, 0, 0}, {0, 6, 0}, 40.0, &pts);  // floor
    s.rectangle({x0, 3, -1.8}, {length, 0, 0}, {0, 0, 3}, 40.0, &pts);   // left wall
    s.rectangle({x0, -3, -1.8}, {length, 0, 0}, {0, 0, 3}, 40.0, &pts);  // right wall
    return pts;
  };
  const NdtVoxelMap map = mapOf(corridor(1, 20.0));
  const PointCloudXYZ scan = corridor(2, 12.0);  // truth: identity; no end in sight
  const Eigen::Isometry3d guess = makePose(0.3, 0.15, 0, 0, 0, 0);
  const Eigen::Isometry3d anchor = makePose(0.5, 0.4, 0.2, 0, 0, 0.5);
  P2dNdtParams params;
  // Random sampling gives the corridor's x a scaled curvature of 5e-3 of the largest (y:
  // 2.6e-2) and a slow creep along it: this scene's threshold and epsilon are wider.
  params.degenerate_curvature_ratio = 0.01;
  params.translation_epsilon_m = 0.01;
  P2dNdt ndt(params);
  const NdtResult plain = ndt.align(map, scan, guess);
  ASSERT_TRUE(plain.converged) << plain.reason << ": " << plain.detail << "; eigenvalues "
                               << plain.hessian_eigenvalues.transpose();
  EXPECT_NEAR(plain.pose.translation().x(), 0.3, 0.02);  // the guess's
  EXPECT_NEAR(plain.pose.translation().y(), 0.0, 0.01);  // the scan's
  EXPECT_EQ(plain.unobserved_directions, 0);
  const NdtResult anchored = ndt.align(map, scan, guess, {}, &anchor);
  ASSERT_TRUE(anchored.converged) << anchored.reason;
  EXPECT_EQ(anchored.unobserved_directions, 1);
  EXPECT_NEAR(anchored.pose.translation().x(), 0.5, 0.02);  // the anchor's
  EXPECT_NEAR(anchored.pose.translation().y(), 0.0, 0.01);  // still the scan's
  EXPECT_NEAR(anchored.pose.translation().z(), 0.0, 0.01);
  EXPECT_LT(rotationErrorDeg(anchored.pose, Eigen::Isometry3d::Identity()), 0.05);
}

TEST(ChunkPoolTest, EveryChunkRunsOnceInEveryLoopAndCallersNeverBlockEachOther) {
  for (int helpers : {0, 1, 3}) {
    ChunkPool pool(helpers);
    EXPECT_EQ(pool.helpers(), helpers);
    for (int loop = 0; loop < 300; ++loop) {  // many short loops: stale helpers must not claim
      const int count = 1 + loop % 37;
      std::vector<std::atomic<int>> runs(count);
      pool.run(count, [&](int chunk) { runs[chunk].fetch_add(1); });
      for (int chunk = 0; chunk < count; ++chunk) ASSERT_EQ(runs[chunk].load(), 1) << loop;
    }
  }
  // Two callers at once: one gets the helpers, the other runs its loop alone; both complete.
  ChunkPool pool(1);
  std::atomic<long> total{0};
  auto caller = [&] {
    for (int loop = 0; loop < 200; ++loop) pool.run(16, [&](int chunk) { total += chunk; });
  };
  std::thread a(caller), b(caller);
  a.join();
  b.join();
  EXPECT_EQ(total.load(), 2L * 200 * (15 * 16 / 2));
  pool.run(0, [&](int) { FAIL() << "no chunk to run"; });
}

TEST_F(P2dNdtTest, ResultDoesNotDependOnThreadCount) {
  NdtResult results[2];
  for (int threads : {1, 2}) {
    P2dNdtParams params;
    params.num_threads = threads;
    P2dNdt ndt(params);
    results[threads - 1] = ndt.align(map_, scan_, makePose(0.3, 0.2, 0, 0, 0, 2));
  }
  EXPECT_EQ(results[0].iterations, results[1].iterations);
  EXPECT_LT((results[0].pose.matrix() - results[1].pose.matrix()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(results[0].score, results[1].score, 1e-9);
  EXPECT_LT((results[0].covariance - results[1].covariance).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(P2dNdtTest, CovarianceAndHessianEigenvaluesDescribeAWellConstrainedScene) {
  P2dNdt ndt;
  const NdtResult r = ndt.align(map_, scan_, kIdentity);
  ASSERT_TRUE(r.converged);
  EXPECT_GT(r.hessian_eigenvalues(0), 0.0);
  for (int i = 1; i < 6; ++i) EXPECT_GE(r.hessian_eigenvalues(i), r.hessian_eigenvalues(i - 1));
  Eigen::SelfAdjointEigenSolver<Matrix6d> solver(r.covariance);
  EXPECT_GT(solver.eigenvalues()(0), 0.0);
  EXPECT_LT(std::sqrt(r.covariance.topLeftCorner<3, 3>().diagonal().maxCoeff()), 0.01);  // < 1 cm
}

TEST_F(P2dNdtTest, OffsetStartIsNotStoppedEarly) {
  P2dNdt ndt;
  const NdtResult r = ndt.align(map_, scan_, truth_ * makePose(0.6, -0.5, 0.1, 0, 0, -3));
  EXPECT_TRUE(r.converged) << r.reason;
  EXPECT_GT(r.iterations, 2);
  EXPECT_LT(translationError(r.pose, truth_), 0.01);
  EXPECT_LT(rotationErrorDeg(r.pose, truth_), 0.05);
}

TEST_F(P2dNdtTest, SparseStartReachesTheFullSourceOptimumWithFewerFullSteps) {
  const Eigen::Isometry3d start = truth_ * makePose(0.6, -0.5, 0.1, 0, 0, -3);
  P2dNdtParams full_params;
  full_params.subset_stride = 1;
  P2dNdt full(full_params), sparse;  // the default starts on every 4th point
  ASSERT_GT(sparse.params().subset_stride, 1);
  const NdtResult a = full.align(map_, scan_, start), b = sparse.align(map_, scan_, start);
  ASSERT_TRUE(a.converged) << a.reason;
  ASSERT_TRUE(b.converged) << b.reason;
  EXPECT_EQ(a.subset_iterations, 0);
  EXPECT_GT(b.subset_iterations, 2);  // the way from the start is made on the subset
  EXPECT_LT(b.iterations - b.subset_iterations, a.iterations / 2);
  // The same optimum: both stop within their 1 mm / 1e-4 rad Newton steps of it.
  EXPECT_LT(translationError(a.pose, b.pose), 0.002);
  EXPECT_LT(rotationErrorDeg(a.pose, b.pose), 0.01);
  EXPECT_LT(translationError(b.pose, truth_), 0.01);
  EXPECT_EQ(b.valid_points, a.valid_points);  // health fields are of the full source
  EXPECT_NEAR(b.nvtl, a.nvtl, 0.01 * a.nvtl);
  EXPECT_NEAR(b.matched_points, a.matched_points, 0.001 * a.matched_points);

  P2dNdtParams small_subset;  // a subset below subset_min_points: the full source from the start
  small_subset.subset_min_points = static_cast<int>(scan_.size());
  const NdtResult c = P2dNdt(small_subset).align(map_, scan_, start);
  EXPECT_EQ(c.subset_iterations, 0);
  EXPECT_TRUE(c.pose.isApprox(a.pose, 0.0));

  P2dNdtParams short_budget;  // the sparse run ends at max_iterations: the full run starts over
  short_budget.max_iterations = 2;
  const NdtResult d = P2dNdt(short_budget).align(map_, scan_, start);
  EXPECT_EQ(d.reason, "max_iterations");
  EXPECT_EQ(d.subset_iterations, 2);
  EXPECT_EQ(d.iterations, 4);  // two wasted on the subset, two on the full source
  P2dNdtParams short_full = short_budget;
  short_full.subset_stride = 1;
  EXPECT_TRUE(d.pose.isApprox(P2dNdt(short_full).align(map_, scan_, start).pose, 0.0));
}

TEST(P2dNdtSparseStartTest, ACorridorIsRegisteredFromTheGuessOnEveryPoint) {
  // Two walls and a floor along x: only the walls' ends observe x (scaled curvature below
  // subset_min_curvature_ratio), so the sparse run's result is discarded and the full run
  // starts from the guess: the same pose, to the bit, as without the sparse start.
  auto corridor = [](uint32_t seed) {
    SurfaceSampler s(seed, 0.01);
    PointCloudXYZ pts;
    s.rectangle({-30, 3, -1.8}, {60, 0, 0}, {0, 0, 4}, 12.0, &pts);
    s.rectangle({-30, -3, -1.8}, {60, 0, 0}, {0, 0, 4}, 12.0, &pts);
    s.rectangle({-30, -3, -1.8}, {60, 0, 0}, {0, 6, 0}, 6.0, &pts);
    return pts;
  };
  const NdtVoxelMap map = mapOf(corridor(1));
  const Eigen::Isometry3d truth = makePose(0.0, 0.12, 0.03, 0.3, -0.2, 1.5);
  const PointCloudXYZ scan = transformed(corridor(2), truth.inverse());
  const Eigen::Isometry3d guess = makePose(0.4, 0.0, 0.0, 0, 0, 0);
  P2dNdtParams full_params;
  full_params.subset_stride = 1;
  const NdtResult full = P2dNdt(full_params).align(map, scan, guess);
  const NdtResult sparse = P2dNdt().align(map, scan, guess);
  const Vector6d& eig = full.hessian_eigenvalues;  // unscaled: rotations weigh r^2 more
  const double weakest = eig.cwiseAbs().minCoeff() / eig.cwiseAbs().maxCoeff();
  EXPECT_LT(weakest, 1e-2) << "the scene must observe x weakly, or it tests nothing";
  EXPECT_GT(sparse.subset_iterations, 0);  // it ran, and was not used
  EXPECT_TRUE(sparse.pose.isApprox(full.pose, 0.0));
  EXPECT_EQ(sparse.iterations - sparse.subset_iterations, full.iterations);
  EXPECT_EQ(sparse.reason, full.reason);
  P2dNdtParams unchecked;  // without the curvature check the sparse start is kept: another pose
  unchecked.subset_min_curvature_ratio = 0.0;
  EXPECT_FALSE(P2dNdt(unchecked).align(map, scan, guess).pose.isApprox(full.pose, 1e-9));
}

TEST_F(P2dNdtTest, EmptyNanAndTinyScansAreTooFewPoints) {
  P2dNdt ndt;
  const PointCloudXYZ nan_scan(1000, Eigen::Vector3f(NAN, NAN, NAN));
  const PointCloudXYZ tiny(scan_.begin(), scan_.begin() + 10), empty;
  for (const PointCloudXYZ* scan : {&empty, &nan_scan, &tiny}) {
    const NdtResult r = ndt.align(map_, *scan, kIdentity);
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.reason, "too_few_points");
    EXPECT_TRUE(r.pose.isApprox(kIdentity));  // the guess is returned, flagged
  }
}

TEST_F(P2dNdtTest, EmptyMapAndFarPriorHaveNoCorrespondences) {
  P2dNdt ndt;
  EXPECT_EQ(ndt.align(NdtVoxelMap(), scan_, kIdentity).reason, "no_correspondences");
  const NdtResult far = ndt.align(map_, scan_, makePose(200, 0, 0, 0, 0, 0));
  EXPECT_FALSE(far.converged);
  EXPECT_EQ(far.reason, "no_correspondences");
}

TEST_F(P2dNdtTest, BadPriorIsNeverSilentlyAccepted) {
  P2dNdt ndt;
  const NdtResult nan_guess = ndt.align(map_, scan_, makePose(NAN, 0, 0, 0, 0, 0));
  EXPECT_FALSE(nan_guess.converged);
  EXPECT_EQ(nan_guess.reason, "diverged");
  // 9 m and 40 deg off, inside the map: whatever happens, a wrong pose must not be "converged".
  const NdtResult wrong = ndt.align(map_, scan_, truth_ * makePose(6, -7, 0, 0, 0, 40));
  if (wrong.converged) {
    EXPECT_LT(translationError(wrong.pose, truth_), 0.05);
  } else {
    EXPECT_NE(wrong.reason, "converged");
  }
}

TEST_F(P2dNdtTest, PoorFitIsFlaggedLowScore) {
  P2dNdtParams params;
  params.min_nvtl = 2.0;  // above what this scene reaches (~1.2): every optimum is "poor"
  P2dNdt ndt(params);
  const NdtResult r = ndt.align(map_, scan_, kIdentity);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.reason, "low_score") << r.detail;
  EXPECT_LT(translationError(r.pose, truth_), 0.01);  // the pose is still returned, flagged
}

TEST(P2dNdtParamsTest, DefaultsAreInTheirDeclaredRanges) {
  RangeCheckVisitor v;
  SlidingWindowNdtParams window;
  window.visit(v);
  ScanAnalysisParams analysis;
  analysis.visit(v);
  EXPECT_TRUE(v.errors.empty()) << v.errors.front();
  EXPECT_EQ(window.check(), "");
  window.idm_resolutions_m = {1.0, 2.0, 4.0};
  EXPECT_NE(window.check().find("idm_resolutions_m"), std::string::npos);
}

// ------------------------------------------------------------------------------------------
// IDM-NDT and the sliding window
// ------------------------------------------------------------------------------------------

TEST(P2dNdtIdmTest, CoarseToFineRecoversLargeOffsets) {
  SlidingWindowNdt matcher;
  matcher.addScan(makeYard(1), kIdentity);
  const Eigen::Isometry3d truth = makePose(0.3, 0.2, 0.0, 0, 0, 2);
  const PointCloudXYZ scan = transformed(makeYard(2), truth.inverse());
  const NdtResult r = matcher.alignIdm(scan, truth * makePose(2.0, -1.5, 0.2, 0, 0, 12));
  EXPECT_TRUE(r.converged) << r.reason << ": " << r.detail;
  ASSERT_EQ(r.levels.size(), 3u);
  EXPECT_DOUBLE_EQ(r.levels.front().resolution_m, 4.0);
  EXPECT_LT(translationError(r.pose, truth), 0.01);
  EXPECT_LT(rotationErrorDeg(r.pose, truth), 0.05);
}

TEST(SlidingWindowNdtTest, BackgroundUpdateGivesTheSameMapsAsAddScan) {
  SlidingWindowNdtParams params;
  params.window_scans = 3;
  SlidingWindowNdt now(params), background(params);
  for (int k = 0; k < 5; ++k) {
    const Eigen::Isometry3d pose = makePose(0.8 * k, 0.1 * k, 0, 0, 0, 3.0 * k);
    const PointCloudXYZ scan = transformed(makeYard(300 + k, 0.5), pose.inverse());
    now.addScan(scan, pose);
    background.addScanInBackground(scan, pose);
    EXPECT_EQ(background.scanCount(), now.scanCount());  // known before the update ends
  }
  EXPECT_EQ(background.scanCount(), 3u);
  for (size_t level = 0; level < now.maps().size(); ++level) {
    const auto a = now.maps()[level].snapshot(), b = background.maps()[level].snapshot();
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) ASSERT_TRUE(a[i].sums == b[i].sums) << level;
  }
  background.addScanInBackground(makeYard(400, 0.5), Eigen::Isometry3d::Identity());
  background.clear();  // waits for the update, then empties every level
  EXPECT_EQ(background.scanCount(), 0u);
  EXPECT_EQ(background.finestMap().voxelCount(), 0u);
  EXPECT_EQ(background.waitForUpdate(), 0.0);
}

TEST(P2dNdtIdmTest, ScanToWindowOdometryFollowsATrajectory) {
  SlidingWindowNdtParams params;
  params.window_scans = 3;
  SlidingWindowNdt matcher(params);
  const PointCloudXYZ world = makeYard(7);
  Eigen::Isometry3d estimate = kIdentity, previous = kIdentity;
  for (int k = 0; k < 6; ++k) {
    const Eigen::Isometry3d truth = makePose(0.8 * k, 0.3 * k, 0.0, 0, 0, 1.5 * k);
    const PointCloudXYZ scan = transformed(makeYard(20 + k), truth.inverse());
    if (k > 0) {
      const Eigen::Isometry3d guess =
          estimate * (previous.inverse() * estimate);  // constant velocity
      previous = estimate;
      const NdtResult r = matcher.alignPure(scan, k == 1 ? estimate : guess);
      ASSERT_TRUE(r.converged) << "scan " << k << ": " << r.reason;
      estimate = r.pose;
      EXPECT_LT(translationError(estimate, truth), 0.02) << "scan " << k;
    }
    matcher.addScan(scan, estimate);
  }
  EXPECT_EQ(matcher.scanCount(), 3u);
}

// ------------------------------------------------------------------------------------------
// ScanAnalysis (the selection rule) and the voxel filter
// ------------------------------------------------------------------------------------------

PointCloudXYZ groundDisc(uint32_t seed, double radius_m, double z_m) {
  SurfaceSampler s(seed, 0.02);
  PointCloudXYZ pts, square;
  s.rectangle({-radius_m, -radius_m, z_m}, {2 * radius_m, 0, 0}, {0, 2 * radius_m, 0}, 2.0,
              &square);
  for (const auto& p : square)
    if (p.head<2>().norm() < radius_m) pts.push_back(p);
  return pts;
}

TEST(ScanAnalysisTest, CountsClustersWithAtLeastMinPoints) {
  PointCloudXYZ pts = groundDisc(1, 30, -1.8);
  SurfaceSampler s(2, 0.0);
  s.blob({10, 0, -0.5}, 0.5, 50, &pts);   // forward
  s.blob({-3, 10, -0.5}, 0.5, 50, &pts);  // left
  s.blob({2, -12, 0.0}, 0.5, 50, &pts);   // right
  s.blob({5, 12, -0.5}, 0.5, 10, &pts);   // below cluster_min_points
  const ScanAnalysis a = analyzeScan(pts, ScanAnalysisParams());
  EXPECT_EQ(a.cluster_count, 3);
  EXPECT_EQ(a.cluster_sizes, (std::vector<int>{50, 50, 50}));
  EXPECT_EQ(a.clustered_points, 150);
  EXPECT_GT(a.ground_points, 1000);
  EXPECT_TRUE(a.use_idm);  // 3 clusters and share 1/3 are below the thresholds
  EXPECT_NE(a.reason.find("IDM-NDT"), std::string::npos) << a.reason;
}

TEST(ScanAnalysisTest, ClustersJoinOnlyWithinTolerance) {
  for (double gap : {1.4, 1.6}) {
    PointCloudXYZ pts;  // two rows of points along x, `gap` apart
    for (int i = 0; i < 40; ++i) pts.emplace_back(0.05f * i, 0.f, 0.f);
    for (int i = 0; i < 40; ++i) pts.emplace_back(1.95f + gap + 0.05f * i, 0.f, 0.f);
    std::vector<int> all(pts.size());
    std::iota(all.begin(), all.end(), 0);
    const std::vector<int> labels = euclideanClusterLabels(pts, all, 1.5);
    EXPECT_EQ(*std::max_element(labels.begin(), labels.end()) + 1, gap < 1.5 ? 1 : 2) << gap;
  }
}

TEST(ScanAnalysisTest, ClusterLabelsEqualBruteForceSingleLinkage) {
  // Random sparse points in clumps: the cell grid must give the same partition as joining
  // every pair closer than the tolerance (O(n^2) union-find).
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> centre(-12.f, 12.f), offset(-1.2f, 1.2f);
  PointCloudXYZ pts;
  for (int clump = 0; clump < 40; ++clump) {
    const Eigen::Vector3f c(centre(rng), centre(rng), 0.2f * centre(rng));
    for (int i = 0; i < 12; ++i) pts.push_back(c + Eigen::Vector3f(offset(rng), offset(rng), offset(rng)));
  }
  std::vector<int> all(pts.size()), parent(pts.size());
  std::iota(all.begin(), all.end(), 0);
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> root = [&](int i) { return parent[i] == i ? i : parent[i] = root(parent[i]); };
  for (size_t i = 0; i < pts.size(); ++i)
    for (size_t j = i + 1; j < pts.size(); ++j)
      if ((pts[i] - pts[j]).squaredNorm() <= 1.5f * 1.5f) parent[root(i)] = root(j);
  const std::vector<int> labels = euclideanClusterLabels(pts, all, 1.5);
  int clusters = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    clusters += root(i) == static_cast<int>(i);
    for (size_t j = i + 1; j < pts.size(); ++j)
      ASSERT_EQ(labels[i] == labels[j], root(i) == root(j)) << i << " " << j;
  }
  EXPECT_GT(clusters, 5);  // neither one blob nor all apart
  EXPECT_LT(clusters, 400);
}

TEST(ScanAnalysisTest, GroundIsRemovedAndObjectsOnItKept) {
  PointCloudXYZ pts = groundDisc(3, 25, -1.8);
  const size_t ground = pts.size();
  SurfaceSampler s(4, 0.01);
  s.pole(6, 3, -1.8, 0.15, 4.0, 40.0, &pts);  // stands on the ground
  const std::vector<uint8_t> mask = groundMask(pts, ScanAnalysisParams());
  size_t ground_found = 0, pole_as_ground = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (i < ground) ground_found += mask[i];
    if (i >= ground) pole_as_ground += mask[i];
  }
  EXPECT_EQ(ground_found, ground);
  EXPECT_LT(pole_as_ground, 0.1 * (pts.size() - ground));  // at most its foot (< 0.25 m)
  EXPECT_EQ(analyzeScan(pts, ScanAnalysisParams()).cluster_count, 1);
}

TEST(ScanAnalysisTest, CorridorHasAHighAlongTrackShareAndUsesPureNdt) {
  PointCloudXYZ pts = groundDisc(5, 30, -1.8);
  SurfaceSampler s(6, 0.01);
  s.rectangle({-30, 3, -1.8}, {60, 0, 0}, {0, 0, 3}, 5.0, &pts);   // left wall
  s.rectangle({-30, -3, -1.8}, {60, 0, 0}, {0, 0, 3}, 5.0, &pts);  // right wall
  const ScanAnalysis a = analyzeScan(pts, ScanAnalysisParams());
  EXPECT_EQ(a.cluster_count, 2);
  EXPECT_GT(a.along_track_share, 0.8);
  EXPECT_FALSE(a.use_idm) << a.reason;
}

TEST(ScanAnalysisTest, ManyClustersUsePureNdt) {
  PointCloudXYZ pts = groundDisc(7, 30, -1.8);
  SurfaceSampler s(8, 0.01);
  for (int k = 0; k < 12; ++k) {  // poles on a ring: share ~ 1/2
    const double a = 2 * M_PI * (k + 0.5) / 12;
    s.pole(15 * std::cos(a), 15 * std::sin(a), -1.8, 0.2, 3.0, 20.0, &pts);
  }
  const ScanAnalysis a = analyzeScan(pts, ScanAnalysisParams());
  EXPECT_EQ(a.cluster_count, 12);
  EXPECT_FALSE(a.use_idm) << a.reason;
}

TEST(ScanAnalysisTest, EmptyAndNanScansChooseIdmWithoutCrashing) {
  const PointCloudXYZ nan_scan(500, Eigen::Vector3f(NAN, 1.f, 2.f)), empty;
  for (const PointCloudXYZ* scan : {&empty, &nan_scan}) {
    const ScanAnalysis a = analyzeScan(*scan, ScanAnalysisParams());
    EXPECT_EQ(a.cluster_count, 0);
    EXPECT_EQ(a.along_track_share, 0.0);
    EXPECT_TRUE(a.use_idm);
  }
}

TEST(ScanAnalysisTest, VoxelFilterKeepsOneCentroidPerVoxel) {
  PointCloudXYZ pts = {
      {0.01f, 0.01f, 0.01f}, {0.09f, 0.09f, 0.09f}, {0.15f, 0.f, 0.f}, {NAN, 0.f, 0.f}};
  const PointCloudXYZ out = voxelDownsample(pts, 0.1);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_LT((out[0] - Eigen::Vector3f(0.05f, 0.05f, 0.05f)).norm(), 1e-6f);
  EXPECT_LT((out[1] - Eigen::Vector3f(0.15f, 0.f, 0.f)).norm(), 1e-6f);
}

}  // namespace
}  // namespace ins_ndt_fdie
