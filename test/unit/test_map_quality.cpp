/** @brief Map quality measures: precision/recall against truth cells, ghost cells of moving
 * objects. */
#include <gtest/gtest.h>

#include "map_quality.h"

#include <vector>

namespace ins_ndt_fdie {
namespace {

/** A grid where the cells of `occupied` hold a hit and `free` a miss (one scan each). */
OccupancyGrid gridWith(const std::vector<Eigen::Vector3f>& occupied,
                       const std::vector<Eigen::Vector3f>& free) {
  OccupancyGrid grid(1.0, OccupancyModel{});
  // from a sensor far above: each endpoint's ray passes only cells above the test cells
  for (const Eigen::Vector3f& p : occupied) grid.insertScan({p.x(), p.y(), 50.5}, {p}, 0.0);
  for (const Eigen::Vector3f& p : free) {  // a ray through p to a point 2 cells below it
    grid.insertScan({p.x(), p.y(), 50.5}, {Eigen::Vector3f(p.x(), p.y(), p.z() - 2.f)}, 0.0);
  }
  return grid;
}

TEST(MapQuality, PrecisionAndRecallCountTheObservedTruthCells) {
  const OccupancyGrid keys(1.0, OccupancyModel{});
  // truth: 4 cells in a row at z = 0.5; the map has 3 of them occupied, one seen free (by a ray
  // to a false cell 2 below it), and one false cell at y = 5
  const std::vector<Eigen::Vector3f> truth_points = {
      {0.5f, 0.5f, 0.5f}, {1.5f, 0.5f, 0.5f}, {2.5f, 0.5f, 0.5f}, {3.5f, 0.5f, 0.5f}};
  const CellSet truth(keys, truth_points);
  const OccupancyGrid map =
      gridWith({{0.5f, 0.5f, 0.5f}, {1.5f, 0.5f, 0.5f}, {2.5f, 0.5f, 0.5f}, {0.5f, 5.5f, 0.5f}},
               {{3.5f, 0.5f, 0.5f}});
  const OccupancyScore exact = scoreAgainstTruth(map, 0.0, truth);
  EXPECT_EQ(exact.map_occupied, 5u);
  EXPECT_EQ(exact.true_positives, 3u);
  EXPECT_EQ(exact.truth_observed, 4u);  // the free one was observed too
  EXPECT_DOUBLE_EQ(exact.precision, 0.6);
  EXPECT_DOUBLE_EQ(exact.recall, 0.75);
  // within one cell the free truth cell has an occupied neighbour; the false cells have none
  const OccupancyScore near = scoreAgainstTruth(map, 0.0, truth, 1);
  EXPECT_DOUBLE_EQ(near.recall, 1.0);
  EXPECT_DOUBLE_EQ(near.precision, 0.6);
}

TEST(MapQuality, ASurfaceOnACellFaceIsInBothCells) {
  const OccupancyGrid keys(1.0, OccupancyModel{});
  // a floor at z = 1 (the face between the cells z 0..1 and 1..2), and a point inside a cell
  const std::vector<Eigen::Vector3f> points = {{0.5f, 0.5f, 1.0f}, {5.5f, 5.5f, 5.5f}};
  const CellSet floor_keyed(keys, points);
  const CellSet shared(keys, points, 1e-4);
  EXPECT_EQ(floor_keyed.size(), 2u);
  EXPECT_FALSE(floor_keyed.contains(*keys.key({0.5, 0.5, 0.5})));
  ASSERT_EQ(shared.size(), 3u);
  EXPECT_TRUE(shared.contains(*keys.key({0.5, 0.5, 0.5})));
  EXPECT_EQ(shared.faces(*keys.key({0.5, 0.5, 0.5})), 1u << 5);  // its +z face
  EXPECT_EQ(shared.faces(*keys.key({0.5, 0.5, 1.5})), 1u << 4);  // its -z face
  EXPECT_EQ(shared.faces(*keys.key({5.5, 5.5, 5.5})), 0u);
  // an edge (x = 1, z = 1) is in the four cells around it
  EXPECT_EQ(CellSet(keys, {Eigen::Vector3f(1.0f, 0.5f, 1.0f)}, 1e-4).size(), 4u);

  // the map has the floor's returns below the face only: exact against the shared surface
  const OccupancyGrid map = gridWith({{0.5f, 0.5f, 0.5f}}, {});
  const OccupancyScore against_floor_keyed = scoreAgainstTruth(map, 0.0, floor_keyed);
  EXPECT_DOUBLE_EQ(against_floor_keyed.precision, 0.0);
  const OccupancyScore against_shared = scoreAgainstTruth(map, 0.0, shared);
  EXPECT_DOUBLE_EQ(against_shared.precision, 1.0);
  // both cells of the floor were observed (the ray crossed the upper one): both recalled
  EXPECT_EQ(against_shared.truth_observed, 2u);
  EXPECT_DOUBLE_EQ(against_shared.recall, 1.0);
}

TEST(MapQuality, GhostTrackerChecksCellsTheDelayAfterTheObjectLeft) {
  const OccupancyGrid map = gridWith({{0.5f, 0.5f, 0.5f}}, {{1.5f, 0.5f, 0.5f}});
  const CellSet no_truth;
  GhostTracker ghosts(2.0);
  ghosts.observe({*map.key({0.5, 0.5, 0.5}), *map.key({1.5, 0.5, 0.5})}, 10.0);
  ghosts.check(map, 11.9, no_truth);
  EXPECT_EQ(ghosts.checked(), 0u);  // not yet 2 s
  ghosts.check(map, 12.0, no_truth);
  EXPECT_EQ(ghosts.checked(), 2u);
  EXPECT_EQ(ghosts.ghosts(), 1u);  // the cell still occupied
  EXPECT_DOUBLE_EQ(ghosts.share(), 0.5);
  // a cell that is static truth is not a moving object's
  const OccupancyGrid keys(1.0, OccupancyModel{});
  const CellSet truth(keys, {Eigen::Vector3f(0.5f, 0.5f, 0.5f)});
  size_t considered = 0;
  const std::vector<uint64_t> cells = {CellSet::code(*map.key({0.5, 0.5, 0.5})),
                                       CellSet::code(*map.key({1.5, 0.5, 0.5}))};
  EXPECT_DOUBLE_EQ(occupiedShare(map, 0.0, cells, truth, &considered), 0.0);
  EXPECT_EQ(considered, 1u);
}

}  // namespace
}  // namespace ins_ndt_fdie
