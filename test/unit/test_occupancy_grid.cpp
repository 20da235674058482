/** @brief OccupancyGrid and ray traversal: known answers of ray casting, clearing, forgetting,
 * export. */
#include <gtest/gtest.h>

#include "map_export.h"
#include "occupancy_grid.h"
#include "png_writer.h"
#include "ray_traversal.h"

#include <octomap/OcTree.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <tuple>
#include <vector>

namespace ins_ndt_fdie {
namespace {

using Cells = std::vector<std::array<int, 3>>;

Cells traversed(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  Cells out;
  traverseCells(from, to, [&](int x, int y, int z) {
    out.push_back({x, y, z});
    return true;
  });
  return out;
}

TEST(RayTraversal, AlongAnAxisVisitsEveryCellAfterTheStartUpToTheEnd) {
  EXPECT_EQ(traversed({0.5, 0.5, 0.5}, {3.5, 0.5, 0.5}), (Cells{{1, 0, 0}, {2, 0, 0}, {3, 0, 0}}));
  EXPECT_EQ(traversed({3.5, 0.5, 0.5}, {0.5, 0.5, 0.5}), (Cells{{2, 0, 0}, {1, 0, 0}, {0, 0, 0}}));
  EXPECT_TRUE(traversed({0.2, 0.3, 0.4}, {0.7, 0.8, 0.9}).empty());
}

TEST(RayTraversal, AShallowDiagonalCrossesTheCellsItPassesInOrder) {
  // from (0.5, 0.5) to (4.5, 1.5) in z = 0: y crosses 1 at x = 2.5 (a tie: x first)
  const Cells cells = traversed({0.5, 0.5, 0.2}, {4.5, 1.5, 0.2});
  ASSERT_EQ(cells.size(), 5u);
  EXPECT_EQ(cells.back(), (std::array<int, 3>{4, 1, 0}));
  for (size_t i = 1; i < cells.size(); ++i) {  // 6-connected steps
    int steps = 0;
    for (int a = 0; a < 3; ++a) steps += std::abs(cells[i][a] - cells[i - 1][a]);
    EXPECT_EQ(steps, 1);
  }
}

class RayTraversalLength : public ::testing::TestWithParam<std::tuple<double, double, double>> {};

TEST_P(RayTraversalLength, VisitsTheManhattanDistanceOfCellsAndEndsAtTheTarget) {
  const auto [dx, dy, dz] = GetParam();
  const Eigen::Vector3d from(0.3, 0.6, 0.1), to = from + Eigen::Vector3d(dx, dy, dz);
  const Cells cells = traversed(from, to);
  int manhattan = 0;
  std::array<int, 3> target;
  for (int a = 0; a < 3; ++a) {
    target[a] = static_cast<int>(std::floor(to[a]));
    manhattan += std::abs(target[a] - static_cast<int>(std::floor(from[a])));
  }
  ASSERT_EQ(static_cast<int>(cells.size()), manhattan);
  if (!cells.empty()) {
    EXPECT_EQ(cells.back(), target);
  }
}

INSTANTIATE_TEST_SUITE_P(Directions, RayTraversalLength,
                         ::testing::Values(std::make_tuple(12.7, 3.1, -2.2),
                                           std::make_tuple(-7.0, -7.0, 0.0),
                                           std::make_tuple(0.0, 0.0, -9.4),
                                           std::make_tuple(25.3, -0.4, 1.9),
                                           std::make_tuple(-3.3, 11.1, 4.4)));

class GridKeys : public ::testing::TestWithParam<Eigen::Vector3d> {};

TEST_P(GridKeys, EqualOctomapKeysAndCentres) {
  const OccupancyGrid grid(0.2, OccupancyModel{});
  octomap::OcTree tree(0.2);
  const Eigen::Vector3d p = GetParam().cast<float>().cast<double>();  // points are floats
  const auto k = grid.key(p);
  ASSERT_TRUE(k.has_value());
  const octomap::OcTreeKey expected =
      tree.coordToKey(octomap::point3d(float(p.x()), float(p.y()), float(p.z())));
  EXPECT_EQ(*k, expected);
  const octomap::point3d c = tree.keyToCoord(expected);
  EXPECT_NEAR((grid.center(*k) - Eigen::Vector3d(c.x(), c.y(), c.z())).norm(), 0.0, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(Points, GridKeys,
                         ::testing::Values(Eigen::Vector3d(0.05, 0.1, 0.3),
                                           Eigen::Vector3d(-0.05, -12.3, 4.0),
                                           Eigen::Vector3d(1234.5, -987.6, -3.3),
                                           Eigen::Vector3d(-0.21, 0.23, -0.45)));

TEST(OccupancyGrid, KeysOutsideTheRangeAndNonFiniteCoordinatesHaveNone) {
  const OccupancyGrid grid(0.1, OccupancyModel{});
  EXPECT_FALSE(grid.key({1e5, 0, 0}).has_value());
  EXPECT_FALSE(grid.key({NAN, 0, 0}).has_value());
}

TEST(OccupancyGrid, AnEndpointIsOccupiedAndTheCellsOnItsRayFree) {
  OccupancyGrid grid(0.2, OccupancyModel{});
  const ScanInsertStats s = grid.insertScan({0.1, 0.1, 0.1}, {Eigen::Vector3f(2.1, 0.1, 0.1)}, 0.0);
  EXPECT_EQ(s.endpoints, 1u);
  EXPECT_EQ(s.free_updates, 10u);  // cells 0..9 along x; cell 10 holds the endpoint
  EXPECT_NEAR(*grid.logOdds(*grid.key({2.1, 0.1, 0.1}), 0.0), 0.85, 1e-6);
  EXPECT_NEAR(*grid.logOdds(*grid.key({1.1, 0.1, 0.1}), 0.0), -0.4, 1e-6);
  EXPECT_FALSE(grid.logOdds(*grid.key({2.5, 0.1, 0.1}), 0.0).has_value());  // beyond: unknown
}

TEST(OccupancyGrid, RayCastingClearsACellThatALaterScanSeesThrough) {
  OccupancyGrid grid(0.2, OccupancyModel{});
  const Eigen::Vector3d origin(0.1, 0.1, 0.1);
  grid.insertScan(origin, {Eigen::Vector3f(5.1, 0.1, 0.1)}, 0.0);
  const auto cell = *grid.key({5.1, 0.1, 0.1});
  ASSERT_TRUE(grid.occupied(cell, 0.0));
  // log-odds 0.85 - 0.4 k: still occupied after 2 rays through it, free after 3
  for (int k = 1; k <= 3; ++k) {
    grid.insertScan(origin, {Eigen::Vector3f(9.1, 0.1, 0.1)}, 0.1 * k);
    EXPECT_NEAR(*grid.logOdds(cell, 0.1 * k), 0.85f - 0.4f * k, 1e-5);
  }
  EXPECT_FALSE(grid.occupied(cell, 0.3));
}

TEST(OccupancyGrid, OccupancyIsClampedAndAHitWinsOverARayOfTheSameScan) {
  OccupancyGrid grid(0.2, OccupancyModel{});
  const Eigen::Vector3d origin(0.1, 0.1, 0.1);
  for (int k = 0; k < 10; ++k)  // the second point's ray passes the first point's cell
    grid.insertScan(origin, {Eigen::Vector3f(3.1, 0.1, 0.1), Eigen::Vector3f(6.1, 0.1, 0.1)}, k);
  EXPECT_NEAR(*grid.logOdds(*grid.key({3.1, 0.1, 0.1}), 9.0), 3.5, 1e-6);
  EXPECT_NEAR(*grid.logOdds(*grid.key({1.1, 0.1, 0.1}), 9.0), -2.0, 1e-6);
}

/** A wall of points at x = x_m spanning y0..y1 and z 0..2 (0.1 m spacing). */
std::vector<Eigen::Vector3f> wall(float x_m, float y0, float y1) {
  std::vector<Eigen::Vector3f> points;
  for (float y = y0; y <= y1; y += 0.1f)
    for (float z = 0.05f; z < 2.f; z += 0.1f) points.emplace_back(x_m, y, z);
  return points;
}

class MovingBox : public ::testing::TestWithParam<int> {};

TEST_P(MovingBox, LeavesNoOccupiedCellsBehind) {
  OccupancyGrid grid(0.2, OccupancyModel{});
  const Eigen::Vector3d origin(0.0, 0.0, 1.0);
  std::set<std::array<int, 3>> box_cells;
  // a 2 m wide box face at x = 10 crossing from y = -10 to 10 at 5 m/s, a static wall at x = 20
  double t = 0.0;
  for (int scan = 0; scan < 60; ++scan, t += 0.1) {
    const float box_y = -10.f + 5.f * float(t);
    std::vector<Eigen::Vector3f> points = wall(10.05f, box_y - 1.f, box_y + 1.f);
    for (const Eigen::Vector3f& p : wall(20.05f, -12.f, 12.f))
      if (std::abs(p.y() * 10.05f / 20.05f - box_y) > 1.1f)
        points.push_back(p);  // not behind the box
    for (const Eigen::Vector3f& p : points)
      if (p.x() < 15.f) {
        const auto k = *grid.key(p.cast<double>());
        box_cells.insert({k[0], k[1], k[2]});
      }
    grid.insertScan(origin, points, t, GetParam());
  }
  const float box_y = -10.f + 5.f * float(t - 0.1);
  size_t ghosts = 0, checked = 0;
  for (const auto& c : box_cells) {
    const Eigen::Vector3d centre = grid.center(octomap::OcTreeKey(c[0], c[1], c[2]));
    // where rays to the static wall pass x = 10 (y within +-6 m, z 0.5..1.5 m), >= 3 s ago
    if (std::abs(centre.y()) < 5.5 && centre.y() < box_y - 3.0 &&
        std::abs(centre.z() - 1.0) < 0.4) {
      ++checked;
      ghosts += grid.occupied(octomap::OcTreeKey(c[0], c[1], c[2]), t);
    }
  }
  EXPECT_GT(checked, 200u);
  EXPECT_EQ(ghosts, 0u);
  EXPECT_TRUE(grid.occupied(*grid.key({20.05, 0.0, 1.0}), t));  // the static wall stays
}

// rays run to the sensor (the default) and rays stopping after 16 cleared cells in a row (with
// 4 or 8, 70-90 of the 216 cells stayed occupied: the regular rays of a static sensor bundle
// the same way every scan and skip the same cells)
INSTANTIATE_TEST_SUITE_P(RayStops, MovingBox, ::testing::Values(0, 16));

class GrazedLayer : public ::testing::TestWithParam<float> {};

TEST_P(GrazedLayer, RaysToTheFarGroundKeepTheGroundTheyGraze) {
  OccupancyModel model;
  model.protect_grazed_layer_min_drop_m = GetParam();
  OccupancyGrid grid(0.2, model);
  // a sensor 1.8 m above flat ground (z = 0.1) driving along x; rings hit the ground 4..30 m
  // ahead: each ground cell is hit when a ring passes over it and grazed by farther rings
  for (int scan = 0; scan < 250; ++scan) {  // 0.2 m a scan: every ground cell gets hits
    const float x0 = 0.2f * scan;
    std::vector<Eigen::Vector3f> points;
    for (float ahead : {4.05f, 6.05f, 9.05f, 14.05f, 22.05f, 30.05f})
      for (int j = -5; j <= 5; ++j) points.emplace_back(x0 + ahead, 0.2f * j + 0.1f, 0.1f);
    grid.insertScan({x0, 0.1, 1.9}, points, 0.1 * scan);
  }
  size_t occupied = 0, cells = 0;
  for (float x = 20.1f; x < 50.f; x += 0.2f, ++cells)
    occupied += grid.occupied(*grid.key({x, 0.1, 0.1}), 25.0);
  if (GetParam() >= 0.f) {
    EXPECT_EQ(occupied, cells);  // every ground cell a ring passed over stays
  } else {
    EXPECT_LT(occupied, cells / 2);  // without: grazing rays clear most of the ground
  }
}

INSTANTIATE_TEST_SUITE_P(ProtectedOrNot, GrazedLayer, ::testing::Values(1.2f, -1.f));

TEST(OccupancyGrid, CellsDecayToUnknownWithoutNewObservations) {
  OccupancyModel model;
  model.decay_log_odds_per_s = 0.5f;
  OccupancyGrid grid(0.2, model);
  grid.insertScan({0.1, 0.1, 0.1}, {Eigen::Vector3f(2.1, 0.1, 0.1)}, 100.0);
  const auto cell = *grid.key({2.1, 0.1, 0.1});
  EXPECT_NEAR(*grid.logOdds(cell, 101.0), 0.35, 1e-5);
  EXPECT_FALSE(grid.logOdds(cell, 101.8).has_value());  // 0.85 / 0.5 = 1.7 s
  EXPECT_EQ(grid.forgetDecayed(102.0), 11u);            // the endpoint and 10 free cells
  EXPECT_EQ(grid.knownCells(), 0u);
  EXPECT_EQ(grid.blockCount(), 0u);
}

TEST(OccupancyGrid, ForgetsBlocksBeyondTheRadiusAndCellsNotObservedSinceATime) {
  OccupancyGrid grid(0.2, OccupancyModel{}, true);
  grid.insertScan({0.1, 0.1, 0.1}, {Eigen::Vector3f(3.1, 0.1, 0.1)}, 0.0);
  grid.insertScan({50.1, 0.1, 0.1}, {Eigen::Vector3f(53.1, 0.1, 0.1)}, 1.0);
  EXPECT_EQ(grid.forgetNotObservedSince(0.0), 0u);
  EXPECT_TRUE(grid.occupied(*grid.key({3.1, 0.1, 0.1}), 1.0));
  EXPECT_EQ(grid.forgetNotObservedSince(1.0), 16u);  // scan 1's endpoint and 15 free cells
  EXPECT_FALSE(grid.logOdds(*grid.key({3.1, 0.1, 0.1}), 1.0).has_value());
  grid.insertScan({0.1, 0.1, 0.1}, {Eigen::Vector3f(3.1, 0.1, 0.1)}, 2.0);
  grid.forgetBeyond({50.0, 0.0}, 10.0);
  EXPECT_FALSE(grid.logOdds(*grid.key({3.1, 0.1, 0.1}), 2.0).has_value());
  EXPECT_TRUE(grid.occupied(*grid.key({53.1, 0.1, 0.1}), 2.0));
}

TEST(MapExport, BinaryOctomapRoundTripsTheGridsOccupancy) {
  OccupancyGrid grid(0.2, OccupancyModel{});
  for (int k = 0; k < 3; ++k) grid.insertScan({0.0, 0.0, 1.5}, wall(8.05f + k, -3.f, 3.f), k);
  const auto dir = std::filesystem::temp_directory_path() / "ins_ndt_fdie_map_export";
  std::filesystem::remove_all(dir);
  const auto paths = writeMapFiles(grid, 2.0, dir.string(), "drive");
  ASSERT_EQ(paths.size(), 4u);
  for (const auto& p : paths) EXPECT_TRUE(std::filesystem::exists(p)) << p;
  octomap::OcTree read_back(0.1);
  ASSERT_TRUE(read_back.readBinary(paths[0]));
  EXPECT_DOUBLE_EQ(read_back.getResolution(), 0.2);
  size_t cells = 0;
  grid.forEachKnown(2.0, [&](const octomap::OcTreeKey& k, float log_odds) {
    ++cells;
    const octomap::OcTreeNode* node = read_back.search(k);
    ASSERT_NE(node, nullptr);
    EXPECT_EQ(read_back.isNodeOccupied(node), log_odds > 0.f);
  });
  EXPECT_GT(cells, 1000u);
  // and the full tree keeps the log-odds
  std::unique_ptr<octomap::AbstractOcTree> full(octomap::AbstractOcTree::read(paths[1]));
  auto* tree = dynamic_cast<octomap::OcTree*>(full.get());
  ASSERT_NE(tree, nullptr);
  const auto k = *grid.key({8.05, 0.0, 1.0});
  EXPECT_NEAR(tree->search(k)->getLogOdds(), *grid.logOdds(k, 2.0), 1e-6);
  std::ifstream png(paths[3], std::ios::binary);
  char signature[8] = {};
  png.read(signature, 8);
  EXPECT_EQ(std::string(signature + 1, 3), "PNG");
}

TEST(MapExport, OctomapBytesReadBackAsTheSameTree) {
  OccupancyGrid grid(0.2, OccupancyModel{});
  grid.insertScan({0.0, 0.0, 1.5}, wall(6.05f, -2.f, 2.f), 0.0);
  const auto tree = toOcTree(grid, 0.0);
  for (bool binary : {true, false}) {
    const OctomapBytes bytes = octomapBytes(*tree, binary);
    EXPECT_EQ(bytes.id, "OcTree");
    const auto back = treeFromBytes(bytes);
    EXPECT_EQ(back->size(), tree->size());
    EXPECT_TRUE(back->isNodeOccupied(back->search(*grid.key({6.05, 0.0, 1.0}))));
  }
}

TEST(MapExport, AnUnwritableFolderIsAnErrorNamingThePath) {
  OccupancyGrid grid(0.2, OccupancyModel{});
  grid.insertScan({0.0, 0.0, 1.5}, wall(6.05f, -2.f, 2.f), 0.0);
  const auto blocker = std::filesystem::temp_directory_path() / "ins_ndt_fdie_map_blocker";
  std::filesystem::remove_all(blocker);
  std::ofstream(blocker.string()) << "a file where the folder should be";
  try {
    writeMapFiles(grid, 0.0, (blocker / "maps").string(), "drive");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(blocker.string()), std::string::npos) << e.what();
  }
  EXPECT_GT(grid.knownCells(), 0u);
}

TEST(PngWriter, RejectsAPixelBufferOfTheWrongSize) {
  EXPECT_THROW(writeRgbPng("/tmp/x.png", 2, 2, std::vector<uint8_t>(5)), std::invalid_argument);
}

}  // namespace
}  // namespace ins_ndt_fdie
