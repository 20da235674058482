/** @brief Unit tests of IDM-NDT, the sliding window, the selection rule and the voxel filter. */
#include "ndt_test_support.h"

#include <gtest/gtest.h>

namespace ins_ndt_fdie {
namespace {

using namespace test_scenes;
using namespace ndt_test;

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

// ScanAnalysis (the selection rule) and the voxel filter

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
    for (int i = 0; i < 12; ++i)
      pts.push_back(c + Eigen::Vector3f(offset(rng), offset(rng), offset(rng)));
  }
  std::vector<int> all(pts.size()), parent(pts.size());
  std::iota(all.begin(), all.end(), 0);
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> root = [&](int i) {
    return parent[i] == i ? i : parent[i] = root(parent[i]);
  };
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
