/** @brief The geometric degeneracy of a registration: corridors, a room, rotated corridors. */
#include "geometric_degeneracy.h"

#include "ndt_test_scenes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ins_ndt_fdie {
namespace {

using test_scenes::SurfaceSampler;

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX(), kY = Eigen::Vector3d::UnitY(),
                      kZ = Eigen::Vector3d::UnitZ();

/** Two walls 6.6 m apart along x over 40 m, 4 m high, on a floor 1.6 m below the origin. */
PointCloudXYZ makeCorridor(uint32_t seed) {
  SurfaceSampler s(seed, 0.01);
  PointCloudXYZ points;
  s.rectangle({-20, -3.3, -1.6}, 40 * kX, 6.6 * kY, 20, &points);  // floor
  s.rectangle({-20, -3.3, -1.6}, 40 * kX, 4 * kZ, 20, &points);    // wall facing +y
  s.rectangle({-20, 3.3, -1.6}, 40 * kX, 4 * kZ, 20, &points);     // wall facing -y
  return points;
}

/** A closed 10 x 8 x 3 m room: floor and four walls. */
PointCloudXYZ makeRoom(uint32_t seed) {
  SurfaceSampler s(seed, 0.01);
  PointCloudXYZ points;
  s.rectangle({-5.3, -4.3, -1.6}, 10 * kX, 8 * kY, 20, &points);
  s.rectangle({-5.3, -4.3, -1.6}, 10 * kX, 3 * kZ, 20, &points);
  s.rectangle({-5.3, 3.7, -1.6}, 10 * kX, 3 * kZ, 20, &points);
  s.rectangle({-5.3, -4.3, -1.6}, 8 * kY, 3 * kZ, 20, &points);
  s.rectangle({4.7, -4.3, -1.6}, 8 * kY, 3 * kZ, 20, &points);
  return points;
}

/** The scene in a 1 m map at `pose` and the measure of the same points registered there. */
GeometricDegeneracy measure(const PointCloudXYZ& scene, const Eigen::Isometry3d& pose,
                            double min_facing_points = 30.0) {
  NdtVoxelMap map;
  map.addScan(scene, pose);
  GeometricDegeneracyParams params;
  params.enabled = true;
  params.min_facing_points = min_facing_points;
  return geometricDegeneracy(map, scene, pose, pose.linear(), params);
}

TEST(GeometricDegeneracy, PlanarityOfAPlaneIsOneAndItsNormalFacesIt) {
  Eigen::Vector3d normal;
  const Eigen::Matrix3d plane_precision =
      Eigen::Vector3d(1 / 0.08, 1 / 0.08, 1 / 8e-4).asDiagonal();
  EXPECT_NEAR(voxelPlanarity(plane_precision, &normal), 0.99, 1e-9);
  EXPECT_NEAR(std::abs(normal.z()), 1.0, 1e-12);
  const Eigen::Matrix3d line_precision = Eigen::Vector3d(1 / 8e-4, 1 / 8e-4, 1 / 0.08).asDiagonal();
  EXPECT_NEAR(voxelPlanarity(line_precision, &normal), 0.0, 1e-9);
  EXPECT_EQ(voxelPlanarity(Eigen::Matrix3d::Zero(), &normal), 0.0);  // no precision: no plane
}

TEST(GeometricDegeneracy, ARoomHasNoDegenerateDirection) {
  const GeometricDegeneracy d = measure(makeRoom(3), Eigen::Isometry3d::Identity());
  ASSERT_TRUE(d.computed);
  EXPECT_EQ(d.degenerate_directions, 0);
  // x-facing walls: 48 m^2 of 20 points/m^2 (960 points), less the voxels they share with
  // the floor and the other walls (not planar).
  EXPECT_GT(d.facing_points(0), 400.0);
  EXPECT_LT(d.facing_points(1), 60 * 20 + 1.0);  // the y-facing walls' 1200 points at most
  EXPECT_LE(d.facing_points.sum() + d.vertical_facing_points, d.matched_points + 1e-6);
}

TEST(GeometricDegeneracy, CountsTheFewPointsFacingAlongACorridor) {
  // A 2 x 2 m panel across the corridor (80 points facing x, 4 voxels) at its far end.
  PointCloudXYZ scene = makeCorridor(4);
  SurfaceSampler s(9, 0.01);
  s.rectangle({15.25, -1.0, 0.0}, 2 * kY, 2 * kZ, 20, &scene);
  const GeometricDegeneracy d = measure(scene, Eigen::Isometry3d::Identity());
  ASSERT_TRUE(d.computed);
  EXPECT_GT(d.facing_points(0), 40.0);  // each voxel's 20 random points: planarity ~0.7
  EXPECT_LT(d.facing_points(0), 81.0);
  EXPECT_NEAR(std::abs(d.directions_map.col(0).x()), 1.0, 1e-3);
  EXPECT_EQ(d.degenerate_directions, 0);  // 30 facing points are enough
  EXPECT_EQ(measure(scene, Eigen::Isometry3d::Identity(), 100.0).degenerate_directions, 1);
}

TEST(GeometricDegeneracy, NoMatchedPointIsNotJudged) {
  const NdtVoxelMap empty;
  const GeometricDegeneracy d =
      geometricDegeneracy(empty, makeCorridor(2), Eigen::Isometry3d::Identity(),
                          Eigen::Matrix3d::Identity(), GeometricDegeneracyParams());
  EXPECT_FALSE(d.computed);
  EXPECT_EQ(d.matched_points, 0);
  EXPECT_EQ(d.degenerate_directions, 0);
}

/** A corridor rotated by a yaw in the map, the vehicle aligned with it. */
class RotatedCorridor : public ::testing::TestWithParam<double> {};

TEST_P(RotatedCorridor, FlagsTheAlongCorridorTranslationOnly) {
  const double yaw_deg = GetParam();
  const Eigen::Isometry3d pose = test_scenes::makePose(120.0, -40.0, 3.0, 0.0, 0.0, yaw_deg);
  const GeometricDegeneracy d = measure(makeCorridor(7), pose);
  ASSERT_TRUE(d.computed);
  EXPECT_EQ(d.degenerate_directions, 1);
  EXPECT_LT(d.facing_points(0), 10.0);
  EXPECT_GT(d.facing_points(1), 2000.0);        // the walls: 2 x 160 m^2 of 20 points/m^2
  EXPECT_GT(d.vertical_facing_points, 2000.0);  // the floor
  const double yaw = yaw_deg * M_PI / 180.0;
  const Eigen::Vector3d along_map(std::cos(yaw), std::sin(yaw), 0.0);
  EXPECT_NEAR(std::abs(d.directions_map.col(0).dot(along_map)), 1.0, 1e-4);
  EXPECT_NEAR(std::abs(d.directions_vehicle.col(0).x()), 1.0, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Yaws, RotatedCorridor, ::testing::Values(0.0, 30.0, 90.0, 135.0, -60.0));

TEST(GeometricDegeneracy, InflatesTheRegistrationCovarianceAlongTheDegenerateDirectionOnly) {
  // A corridor along yaw 30 deg: its along direction first, the degenerate one.
  const Eigen::Vector3d along(std::cos(M_PI / 6), std::sin(M_PI / 6), 0.0);
  const Eigen::Vector3d across(-std::sin(M_PI / 6), std::cos(M_PI / 6), 0.0);
  GeometricDegeneracy d;
  d.computed = true;
  d.directions_map << along, across;
  d.degenerate_directions = 1;
  const Matrix6d registration = Matrix6d::Identity() * 1e-6;
  const Matrix6d inflated = inflatedAlongDegenerateDirections(registration, d, 2.0);
  const Eigen::Matrix3d position = inflated.topLeftCorner<3, 3>();
  EXPECT_NEAR(along.dot(position * along), 4.0 + 1e-6, 1e-12);
  EXPECT_NEAR(across.dot(position * across), 1e-6, 1e-12);
  EXPECT_NEAR(position(2, 2), 1e-6, 1e-12);
  EXPECT_TRUE((inflated.bottomRightCorner<3, 3>() == registration.bottomRightCorner<3, 3>()));
  EXPECT_TRUE((inflated.topRightCorner<3, 3>() == registration.topRightCorner<3, 3>()));
  d.degenerate_directions = 0;  // nothing degenerate: unchanged
  EXPECT_TRUE(inflatedAlongDegenerateDirections(registration, d, 2.0) == registration);
}

}  // namespace
}  // namespace ins_ndt_fdie
