/** @brief Unit tests of P2D-NDT registration: known transforms, derivatives, threads, bad input. */
#include "ndt_test_support.h"

#include <gtest/gtest.h>

#include <string>

namespace ins_ndt_fdie {
namespace {

using namespace test_scenes;
using namespace ndt_test;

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

class P2dNdtNeighbourModeTest : public P2dNdtTest,
                                public ::testing::WithParamInterface<std::string> {};

TEST_P(P2dNdtNeighbourModeTest, Converges) {
  const std::string mode = GetParam();
  P2dNdtParams params;
  params.neighbour_search = mode;
  P2dNdt ndt(params);
  // direct1 has the narrowest basin (one voxel per point): start 10 cm and 0.5 deg off.
  const NdtResult r = ndt.align(map_, scan_, truth_ * makePose(0.1, -0.05, 0, 0, 0, 0.5));
  EXPECT_TRUE(r.converged) << mode << " " << r.reason;
  EXPECT_LT(translationError(r.pose, truth_), 0.015) << mode;
  EXPECT_LT(rotationErrorDeg(r.pose, truth_), 0.1) << mode;
}

INSTANTIATE_TEST_SUITE_P(P2dNdtTest, P2dNdtNeighbourModeTest,
                         ::testing::Values("direct1", "direct7", "direct27"));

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
}  // namespace
}  // namespace ins_ndt_fdie
