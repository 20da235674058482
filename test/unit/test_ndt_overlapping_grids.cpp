/** @brief Overlapping NDT grids: shifts, summed derivatives, the polish, the real outdoor pair. */
// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's 6x6 SelfAdjointEigenSolver.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <overlapping_grids.h>
#include <scan_analysis.h>
#include <sliding_window_ndt.h>
#include <voxel_filter.h>
#include "ndt_test_scenes.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <ins_ndt_fdie/pcd_file.h>

#include <fstream>
#include <memory>

namespace ins_ndt_fdie {
namespace {

using namespace test_scenes;

const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();

/** The map of `points` translated by `shift` (what SlidingWindowNdt keeps per shifted grid). */
std::unique_ptr<NdtVoxelMap> shiftedMap(const PointCloudXYZ& points, const Eigen::Vector3d& shift,
                                        double resolution_m = 1.0) {
  NdtVoxelMapParams params;
  params.resolution_m = resolution_m;
  auto map = std::make_unique<NdtVoxelMap>(params);
  map->addScan(points, Eigen::Isometry3d(Eigen::Translation3d(shift)));
  return map;
}

TEST(OverlappingGridsTest, ShiftsAreHalfVoxelsWithEveryAxisShiftedInHalfTheGrids) {
  EXPECT_TRUE(overlappingGridShifts(3, 1.0).empty());
  EXPECT_TRUE(overlappingGridShifts(0, 1.0).empty());
  ASSERT_EQ(overlappingGridShifts(1, 2.0).size(), 1u);
  EXPECT_EQ(overlappingGridShifts(1, 2.0)[0], Eigen::Vector3d::Zero());
  EXPECT_EQ(overlappingGridShifts(2, 2.0)[1], Eigen::Vector3d(1.0, 1.0, 1.0));
  for (int grids : {4, 8}) {
    const std::vector<Eigen::Vector3d> shifts = overlappingGridShifts(grids, 2.0);
    ASSERT_EQ(static_cast<int>(shifts.size()), grids);
    EXPECT_EQ(shifts[0], Eigen::Vector3d::Zero());
    Eigen::Vector3d shifted_count = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& s : shifts) {
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_TRUE(s[axis] == 0.0 || s[axis] == 1.0) << grids << " grids, axis " << axis;
        shifted_count[axis] += s[axis] == 1.0;
      }
    }
    EXPECT_EQ(shifted_count, Eigen::Vector3d::Constant(grids / 2.0)) << grids << " grids";
  }
}

class OverlappingGridsSceneTest : public ::testing::Test {
 protected:
  PointCloudXYZ map_points_ = makeYard(1);
  Eigen::Isometry3d truth_ = makePose(0.35, -0.25, 0.08, 0.8, -0.6, 4.0);  // sensor -> map
  PointCloudXYZ scan_ = transformed(makeYard(2), truth_.inverse());
};

TEST_F(OverlappingGridsSceneTest, OneGridIsPlainEvaluateAndAWholeVoxelShiftChangesNothing) {
  // A shift by a whole voxel gives the same voxels translated: the shifted chart (pose moved by
  // s, centre c + s) must then reproduce the unshifted derivatives (to the 15 um quanta).
  auto map = shiftedMap(map_points_, Eigen::Vector3d::Zero());
  auto whole = shiftedMap(map_points_, Eigen::Vector3d(1.0, -2.0, 1.0));
  P2dNdt ndt;
  ndt.setSource(scan_);
  const Eigen::Isometry3d pose = truth_ * makePose(0.05, -0.03, 0.02, 0.2, 0.1, -0.5);
  const Eigen::Vector3d center = pose.translation() + Eigen::Vector3d(0.2, 0.1, 0.0);
  const NdtDerivatives plain = ndt.evaluate(*map, pose, center, true);
  const NdtDerivatives one =
      evaluateOverlappingGrids(ndt, {{map.get(), Eigen::Vector3d::Zero()}}, pose, center, true);
  EXPECT_EQ(one.score, plain.score);
  EXPECT_EQ(one.gradient, plain.gradient);
  EXPECT_EQ(one.hessian, plain.hessian);
  const NdtDerivatives moved = evaluateOverlappingGrids(
      ndt, {{whole.get(), Eigen::Vector3d(1.0, -2.0, 1.0)}}, pose, center, true);
  EXPECT_EQ(moved.matched_points, plain.matched_points);
  EXPECT_NEAR(moved.score, plain.score, 1e-6 * plain.score);
  EXPECT_LT((moved.gradient - plain.gradient).norm(), 1e-4 * plain.gradient.norm());
  EXPECT_LT((moved.hessian - plain.hessian).norm(), 1e-4 * plain.hessian.norm());
}

TEST_F(OverlappingGridsSceneTest, SummedDerivativesMatchNumericDifferentiation) {
  // Each grid's neighbour voxels kept fixed (one P2dNdt per grid) make the sum smooth; its
  // numeric derivatives in the common chart must match the summed analytic ones.
  const std::vector<Eigen::Vector3d> shifts = overlappingGridShifts(4, 1.0);
  std::vector<std::unique_ptr<NdtVoxelMap>> maps;
  std::vector<ShiftedGrid> grids;
  std::vector<P2dNdt> kept(shifts.size());
  const Eigen::Isometry3d pose = truth_ * makePose(0.12, -0.08, 0.05, 0.5, 0.3, -1.0);
  const Eigen::Vector3d center = pose.translation() + Eigen::Vector3d(0.3, -0.2, 0.1);
  for (size_t g = 0; g < shifts.size(); ++g) {
    maps.push_back(shiftedMap(map_points_, shifts[g]));
    grids.push_back({maps.back().get(), shifts[g]});
    kept[g].setSource(scan_);
    Eigen::Isometry3d shifted = pose;
    shifted.translation() += shifts[g];
    kept[g].evaluateAndKeepNeighbours(*maps.back(), shifted, center + shifts[g], false);
  }
  P2dNdt ndt;
  ndt.setSource(scan_);
  const NdtDerivatives d = evaluateOverlappingGrids(ndt, grids, pose, center, true);
  auto score = [&](const Vector6d& delta) {
    double sum = 0.0;
    for (size_t g = 0; g < shifts.size(); ++g) {
      Eigen::Isometry3d shifted = applyIncrement(pose, delta, center);
      shifted.translation() += shifts[g];
      sum += kept[g].evaluateWithKeptNeighbours(shifted, center + shifts[g], false).score;
    }
    return sum;
  };
  EXPECT_EQ(score(Vector6d::Zero()), d.score);
  expectDerivativesMatchNumeric(score, d.gradient, d.hessian, 1e-6, 1e-5);
}

TEST_F(OverlappingGridsSceneTest, PolishKeepsARegistrationAtTheTruthAndRaisesTheSummedScore) {
  const std::vector<Eigen::Vector3d> shifts = overlappingGridShifts(4, 1.0);
  std::vector<std::unique_ptr<NdtVoxelMap>> maps;
  std::vector<ShiftedGrid> grids;
  for (const Eigen::Vector3d& s : shifts) {
    maps.push_back(shiftedMap(map_points_, s));
    grids.push_back({maps.back().get(), s});
  }
  P2dNdt ndt;
  NdtResult r = ndt.align(*maps[0], scan_, truth_ * makePose(0.2, -0.1, 0.05, 0, 0, 1.5));
  ASSERT_TRUE(r.converged) << r.reason;
  const NdtResult single = r;
  const double before =
      evaluateOverlappingGrids(ndt, grids, r.pose, r.pose.translation(), false).score;
  const int steps = polishOnOverlappingGrids(ndt, grids, 10.0, OverlapPolishParams(), &r);
  EXPECT_EQ(steps, 1);
  const double after =
      evaluateOverlappingGrids(ndt, grids, r.pose, r.pose.translation(), false).score;
  EXPECT_GT(after, before);
  EXPECT_LT(translationError(r.pose, single.pose), 0.01);  // a polish, not a new registration
  EXPECT_LT(translationError(r.pose, truth_), 0.015);
  EXPECT_LT(rotationErrorDeg(r.pose, truth_), 0.1);
  EXPECT_EQ(r.score, single.score);  // the health fields stay the single grid's

  NdtResult unconverged = single;  // only converged results are polished
  unconverged.converged = false;
  EXPECT_EQ(polishOnOverlappingGrids(ndt, grids, 10.0, OverlapPolishParams(), &unconverged), 0);
  EXPECT_TRUE(unconverged.pose.isApprox(single.pose, 0.0));
  NdtResult alone = single;  // one grid: nothing to polish on
  EXPECT_EQ(polishOnOverlappingGrids(ndt, {grids[0]}, 10.0, OverlapPolishParams(), &alone), 0);
}

TEST_F(OverlappingGridsSceneTest, SlidingWindowKeepsShiftedGridsInStepAndRegisters) {
  SlidingWindowNdtParams params;
  params.window_scans = 2;
  params.overlapping_grids = 3;
  EXPECT_NE(params.check().find("overlapping_grids"), std::string::npos);
  params.overlapping_grids = 4;
  EXPECT_EQ(params.check(), "");
  SlidingWindowNdt window(params);
  ASSERT_EQ(window.shiftedMaps().size(), 3u);
  SlidingWindowNdtParams one_grid_params = params;  // the same window without the polish
  one_grid_params.overlapping_grids = 1;
  SlidingWindowNdt one_grid(one_grid_params);
  for (int k = 0; k < 3; ++k) {  // the third drops one
    window.addScan(map_points_, kIdentity);
    one_grid.addScan(map_points_, kIdentity);
  }
  for (const NdtVoxelMap& map : window.shiftedMaps()) {
    EXPECT_EQ(map.scanCount(), 2u);
    EXPECT_EQ(map.resolution(), window.finestMap().resolution());
  }
  const std::vector<Eigen::Vector3d> shifts = overlappingGridShifts(4, 1.0);
  std::vector<ShiftedGrid> grids{{&window.finestMap(), shifts[0]}};
  for (size_t k = 0; k < window.shiftedMaps().size(); ++k)
    grids.push_back({&window.shiftedMaps()[k], shifts[k + 1]});
  P2dNdt summed;
  summed.setSource(scan_);
  auto summedScore = [&](const Eigen::Isometry3d& pose) {
    return evaluateOverlappingGrids(summed, grids, pose, pose.translation(), false).score;
  };
  for (bool idm : {false, true}) {
    const Eigen::Isometry3d start = truth_ * makePose(0.2, -0.1, 0.05, 0, 0, 1.5);
    const NdtResult r = window.align(scan_, start, idm);
    const NdtResult single = one_grid.align(scan_, start, idm);
    EXPECT_TRUE(r.converged) << r.reason;
    // One polish step at most; it is taken only when it raises the summed score (when the
    // single-grid optimum already sits at a higher summed score, 0 steps are right).
    EXPECT_LE(r.overlap_iterations, 1) << "idm " << idm;
    EXPECT_GE(summedScore(r.pose), summedScore(single.pose)) << "idm " << idm;
    if (r.overlap_iterations == 0) {
      EXPECT_TRUE(r.pose.isApprox(single.pose, 0.0));
    }
    EXPECT_LT(translationError(r.pose, truth_), 0.015) << "idm " << idm;
    EXPECT_LT(rotationErrorDeg(r.pose, truth_), 0.1) << "idm " << idm;
  }
  SlidingWindowNdt plain{SlidingWindowNdtParams()};
  EXPECT_TRUE(plain.shiftedMaps().empty());  // the default: one grid, no polish
}

PointCloudXYZ readPoints(const std::string& path) {
  PointCloudXYZ points;
  for (const LidarPoint& p : readPcdFile(path).points) points.emplace_back(p.x, p.y, p.z);
  return points;
}

TEST(OverlappingGridsRealTest, OutdoorPairMeetsIssue5WithGroundHeightOnlyAndFourGrids) {
  // Issue 5's setting: 0.1 m voxel input, 1 m, direct7, identity start (as bench ndt).
  const std::string dir = test::sharedDataDir() + "/real/scan_pair_outdoor";
  if (!test::exists(dir)) GTEST_SKIP() << "shared data absent: " << dir;
  const PointCloudXYZ target = voxelDownsample(readPoints(dir + "/251370668.pcd"), 0.1);
  const PointCloudXYZ source = voxelDownsample(readPoints(dir + "/251371071.pcd"), 0.1);
  std::ifstream file(dir + "/relative.txt");
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) file >> m(i / 4, i % 4);
  Eigen::Isometry3d reference(m);
  reference.linear() = Eigen::Quaterniond(m.topLeftCorner<3, 3>()).normalized().matrix();
  const std::vector<uint8_t> ground = analyzeScan(source, ScanAnalysisParams()).ground;
  SlidingWindowNdtParams params;
  params.window_scans = 1;
  params.overlapping_grids = 4;
  SlidingWindowNdt window(params);
  window.addScan(target, kIdentity);
  // Measured: 1.19 cm, 0.086 deg (one grid, ground height-only: 1.49 cm, 0.100 deg; every
  // point in full, one grid: 1.87 cm, 0.077 deg, pcl::NDT 1.86 cm, 0.080 deg).
  for (bool idm : {false, true}) {
    const NdtResult r = window.align(source, kIdentity, idm, ground);
    ASSERT_TRUE(r.converged) << r.reason;
    EXPECT_EQ(r.overlap_iterations, 1);
    EXPECT_LT(translationError(r.pose, reference), 0.0135) << "idm " << idm;
    EXPECT_LT(rotationErrorDeg(r.pose, reference), 0.095) << "idm " << idm;
  }
}

}  // namespace
}  // namespace ins_ndt_fdie
