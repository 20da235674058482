/** @brief Height-only ground points in P2D-NDT: derivatives, and the beam-ring "sticking" they
 * cure. */
// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's 6x6 SelfAdjointEigenSolver.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <p2d_ndt.h>
#include "ndt_test_scenes.h"

#include <gtest/gtest.h>

namespace ins_ndt_fdie {
namespace {

using namespace test_scenes;

constexpr double kSensorHeight_m = 1.9;
constexpr double kPoleDensity = 20.0;  // points per m^2: ~300 pole points vs ~8000 ring points

/**
 * What a VLP-16 sees in a street canyon, in the sensor frame: the rings of its eight lower
 * beams on flat ground (circles around the sensor, 0.2 deg apart), two long walls parallel to
 * x (no along-track information) and four poles (the only along-track information).
 * `sensor_x_m` places the sensor along the street; the walls and poles stay where they are.
 */
PointCloudXYZ canyonScan(uint32_t seed, double sensor_x_m, std::vector<uint8_t>* ground) {
  SurfaceSampler s(seed, 0.01);
  PointCloudXYZ structure, points;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ez = Eigen::Vector3d::UnitZ();
  s.rectangle({-30, 8, -kSensorHeight_m}, 60 * ex, 6 * ez, 15, &structure);
  s.rectangle({-30, -8, -kSensorHeight_m}, 60 * ex, 6 * ez, 15, &structure);
  for (const auto& xy : {Eigen::Vector2d(5, 6), Eigen::Vector2d(-7, -6), Eigen::Vector2d(12, -5),
                         Eigen::Vector2d(-3, 6.5)}) {
    s.pole(xy.x(), xy.y(), -kSensorHeight_m, 0.15, 4.0, kPoleDensity, &structure);
  }
  for (const Eigen::Vector3f& p : structure)
    points.push_back(p - Eigen::Vector3f(sensor_x_m, 0, 0));
  ground->assign(points.size(), 0);
  for (double elevation_deg : {-15.0, -13.0, -11.0, -9.0, -7.0, -5.0}) {
    const double radius = kSensorHeight_m / std::tan(-elevation_deg * M_PI / 180.0);
    for (double azimuth = 0.0; azimuth < 360.0; azimuth += 0.2) {
      const double a = azimuth * M_PI / 180.0;
      const Eigen::Vector3f p(radius * std::cos(a), radius * std::sin(a), -kSensorHeight_m);
      if (std::abs(p.y()) >= 8.0f) continue;  // behind the walls
      points.push_back(p);
      ground->push_back(1);
    }
  }
  return points;
}

NdtVoxelMap canyonMap() {
  std::vector<uint8_t> ground;
  NdtVoxelMap map;
  map.addScan(canyonScan(1, 0.0, &ground), Eigen::Isometry3d::Identity());
  return map;
}

/** The map scan at x = 0 and a scan 0.4 m further down the street (its ground flags). */
class CanyonPairTest : public ::testing::Test {
 protected:
  const NdtVoxelMap map = canyonMap();
  std::vector<uint8_t> ground;
  const PointCloudXYZ scan = canyonScan(2, 0.4, &ground);
  const Eigen::Isometry3d truth = makePose(0.4, 0.0, 0.0, 0, 0, 0);
};

TEST_F(CanyonPairTest, GradientAndHessianMatchNumericDifferentiation) {
  P2dNdtParams params;
  params.hessian = "full";  // the exact Hessian; gauss_newton drops terms on purpose
  P2dNdt ndt(params);
  ndt.setSource(scan, ground);
  const Eigen::Isometry3d pose = makePose(0.45, 0.05, 0.03, 0.3, -0.2, 0.5);
  const Eigen::Vector3d center = pose.translation();
  const NdtDerivatives d = ndt.evaluateAndKeepNeighbours(map, pose, center, true);
  auto score = [&](const Vector6d& delta) {
    return ndt.evaluateWithKeptNeighbours(applyIncrement(pose, delta, center), center, false).score;
  };
  // Ground voxels are ~3 cm thin in z and the rings reach 21 m: the central difference's
  // truncation error (h r / 3 cm)^2 needs h = 2e-6 rad here (1e-5 leaves 1e-4, 4e-6 1e-5).
  expectDerivativesMatchNumeric(score, d.gradient, d.hessian, 1e-6, 2e-6);
}

TEST_F(CanyonPairTest, RingsNoLongerPullTheScanBackToTheMapScan) {
  // The guess is the truth. In full, the ring points (most of the scan) fit the map's rings
  // best with the sensor back where the map scan was: the result "sticks". Height-only ground
  // leaves x to the poles.
  P2dNdt ndt;
  const NdtResult full = ndt.align(map, scan, truth);
  const NdtResult height_only = ndt.align(map, scan, truth, ground);
  EXPECT_GT(std::abs(full.pose.translation().x() - 0.4), 0.1)
      << "the scene should show the sticking (full x " << full.pose.translation().x() << ")";
  EXPECT_TRUE(height_only.converged) << height_only.reason << ": " << height_only.detail;
  EXPECT_LT(translationError(height_only.pose, truth), 0.03);
  EXPECT_LT(rotationErrorDeg(height_only.pose, truth), 0.1);
}

/** NVTL of `points` (flags: height-only) at `pose`: over the 3D points only, or over all. */
double nvtlOf(const NdtVoxelMap& map, const PointCloudXYZ& points,
              const std::vector<uint8_t>& flags, const Eigen::Isometry3d& pose, bool only_3d) {
  P2dNdt ndt;
  ndt.setSource(points, flags);
  const NdtDerivatives d = ndt.evaluate(map, pose, pose.translation(), false);
  return only_3d ? d.full_best_likelihood_sum / d.full_matched_points
                 : d.best_likelihood_sum / d.matched_points;
}

TEST_F(CanyonPairTest, NvtlIsOverThe3dPointsWhenAFifthOrMoreAreThere) {
  PointCloudXYZ structure;
  for (size_t i = 0; i < scan.size(); ++i)
    if (!ground[i]) structure.push_back(scan[i]);
  ASSERT_GT(structure.size(), scan.size() / 5);  // walls and poles: about half the scan
  P2dNdt ndt;
  const NdtResult r = ndt.align(map, scan, truth, ground);
  ASSERT_TRUE(r.converged) << r.reason;
  const double of_structure = nvtlOf(map, structure, {}, r.pose, false);
  EXPECT_NEAR(r.nvtl, of_structure, 1e-9 * of_structure);
  EXPECT_NEAR(nvtlOf(map, scan, ground, r.pose, true), of_structure, 1e-9 * of_structure);
  // The ground's 1D fit is tighter: over all points the NVTL would be higher.
  EXPECT_GT(nvtlOf(map, scan, ground, r.pose, false), of_structure);

  // Mostly ground (every 20th structure point kept): too few 3D points, NVTL over all.
  PointCloudXYZ mostly_ground;
  std::vector<uint8_t> flags;
  for (size_t i = 0, kept = 0; i < scan.size(); ++i) {
    if (!ground[i] && kept++ % 20 != 0) continue;
    mostly_ground.push_back(scan[i]);
    flags.push_back(ground[i]);
  }
  const NdtResult m = ndt.align(map, mostly_ground, truth, flags);
  ASSERT_NE(m.reason, "too_few_points");
  const double of_all = nvtlOf(map, mostly_ground, flags, m.pose, false);
  EXPECT_NEAR(m.nvtl, of_all, 1e-9 * of_all);
}

TEST_F(CanyonPairTest, FlagsMustMatchThePoints) {
  P2dNdt ndt;
  ground.pop_back();
  EXPECT_THROW(ndt.align(map, scan, Eigen::Isometry3d::Identity(), ground), std::invalid_argument);
}

}  // namespace
}  // namespace ins_ndt_fdie
