/** @brief The dynamic map's outputs <-> ROS messages: octomap bytes, occupancy grid, cell cloud. */
#include "map_conversions.h"
#include "octomap_conversions.h"

#include <map_export.h>  // octomapBytes: what the DynamicMap plugin puts in its events

#include "wire_round_trip.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <ros/serialization.h>

#include <cmath>

using namespace ins_ndt_fdie;
namespace rc = ins_ndt_fdie::ros_conversions;

namespace {

using ins_ndt_fdie::test::overTheWire;

octomap::OcTree sampleTree() {
  octomap::OcTree tree(0.2);
  for (double x = 0.0; x < 2.0; x += 0.2) tree.updateNode(octomap::point3d(x, 1.0, 0.5), true);
  tree.updateNode(octomap::point3d(-1.0, -1.0, 0.1), false);
  return tree;
}

}  // namespace

class OctomapBytesRoundTrip : public ::testing::TestWithParam<bool> {};

TEST_P(OctomapBytesRoundTrip, BytesToMessageAndBackAndIntoAnOcTree) {
  const octomap::OcTree tree = sampleTree();
  OctomapBytes bytes = octomapBytes(tree, /*binary=*/GetParam());
  bytes.frame_id = "map", bytes.stamp_s = 1700000000.25;
  const auto m = overTheWire(rc::toRos(bytes));
  EXPECT_EQ(m.header.frame_id, "map");
  EXPECT_NEAR(m.header.stamp.toSec(), 1700000000.25, 1e-6);
  EXPECT_EQ(m.binary, GetParam());
  const OctomapBytes back = rc::fromRos(m);
  EXPECT_EQ(back.data, bytes.data);
  EXPECT_EQ(back.id, "OcTree");
  EXPECT_DOUBLE_EQ(back.resolution, 0.2);
  EXPECT_EQ(back.binary, GetParam());
  // A subscriber reads the message with the OctoMap library: the same occupied cells.
  const auto read = rc::fromOctomap(m);
  auto* t = dynamic_cast<octomap::OcTree*>(read.get());
  ASSERT_NE(t, nullptr);
  ASSERT_NE(t->search(1.0, 1.0, 0.5), nullptr);
  EXPECT_TRUE(t->isNodeOccupied(t->search(1.0, 1.0, 0.5)));
  EXPECT_FALSE(t->isNodeOccupied(t->search(-1.0, -1.0, 0.1)));
  EXPECT_EQ(t->search(5.0, 5.0, 5.0), nullptr);
}
INSTANTIATE_TEST_SUITE_P(BinaryAndFull, OctomapBytesRoundTrip, ::testing::Bool());

TEST(MapConversions, TopViewRoundTripsThroughOccupancyGrid) {
  TopView view;
  view.width = 3, view.height = 2, view.resolution = 0.5;
  view.origin = {-10.25, 4.5};
  view.occupancy = {-1, 0, 100, 0, 0, 100};  // row 0 (min y), then row 1
  view.max_occupied_z = {NAN, NAN, 1.0f, NAN, NAN, 2.0f};
  const auto m = overTheWire(rc::toOccupancyGrid(view, "map", 12.5, -0.75));
  EXPECT_EQ(m.info.width, 3u);
  EXPECT_EQ(m.info.height, 2u);
  EXPECT_FLOAT_EQ(m.info.resolution, 0.5f);
  EXPECT_DOUBLE_EQ(m.info.origin.position.x, -10.25);
  EXPECT_DOUBLE_EQ(m.info.origin.position.z, -0.75);
  EXPECT_EQ(m.info.origin.orientation.w, 1.0);
  // nav_msgs/OccupancyGrid: cell (x=2, y=1) is data[1 * width + 2].
  EXPECT_EQ(m.data[1 * 3 + 2], 100);
  EXPECT_EQ(m.data[0], -1);
  const TopView back = rc::fromOccupancyGrid(m);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_DOUBLE_EQ(back.resolution, 0.5);
  EXPECT_EQ(back.origin, view.origin);
  EXPECT_EQ(back.occupancy, view.occupancy);
  EXPECT_TRUE(std::isnan(back.max_occupied_z[2]));
}

TEST(MapConversions, MalformedOccupancyGridsAreErrors) {
  TopView view;
  view.width = 2, view.height = 2, view.resolution = 1.0, view.occupancy = {0, 0, 0, 0};
  auto m = rc::toOccupancyGrid(view, "map", 0.0);
  m.data.pop_back();
  EXPECT_THROW(rc::fromOccupancyGrid(m), std::runtime_error) << "too few cells";
  m = rc::toOccupancyGrid(view, "map", 0.0);
  m.info.origin.orientation.w = std::sqrt(0.5), m.info.origin.orientation.z = std::sqrt(0.5);
  EXPECT_THROW(rc::fromOccupancyGrid(m), std::runtime_error) << "rotated";
}

TEST(MapConversions, PointsRoundTripThroughPointCloud2) {
  const std::vector<Eigen::Vector3f> points = {
      {1.f, 2.f, 3.f}, {-4.5f, 0.25f, 1e3f}, {0.f, 0.f, 0.f}};
  const auto m = overTheWire(rc::toPointCloud2(points, "map", 3.5));
  EXPECT_EQ(m.header.frame_id, "map");
  EXPECT_EQ(m.width, 3u);
  EXPECT_EQ(m.height, 1u);
  ASSERT_EQ(m.fields.size(), 3u);
  EXPECT_EQ(m.fields[2].name, "z");
  EXPECT_EQ(rc::fromPointCloud2(m), points);
  EXPECT_TRUE(rc::fromPointCloud2(rc::toPointCloud2({}, "map", 0.0)).empty());
}

TEST(MapConversions, CloudsWithoutFloatXyzAreErrors) {
  auto m = rc::toPointCloud2({{1.f, 2.f, 3.f}}, "map", 0.0);
  m.fields[1].name = "intensity";
  EXPECT_THROW(rc::fromPointCloud2(m), std::runtime_error) << "no y";
  m = rc::toPointCloud2({{1.f, 2.f, 3.f}}, "map", 0.0);
  m.fields[0].datatype = sensor_msgs::PointField::FLOAT64;
  EXPECT_THROW(rc::fromPointCloud2(m), std::runtime_error) << "x not float32";
  m = rc::toPointCloud2({{1.f, 2.f, 3.f}}, "map", 0.0);
  m.data.resize(4);
  EXPECT_THROW(rc::fromPointCloud2(m), std::runtime_error) << "truncated data";
}
