/** @brief OccupancyGrid -> octomap::OcTree, OctoMap wire bytes and map files (.bt .ot .pcd .png).
 */
#pragma once

#include "occupancy_grid.h"

#include <octomap/OcTree.h>

#include <memory>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/** The grid's known cells at time t as an OcTree (same resolution and sensor model; pruned). */
std::unique_ptr<octomap::OcTree> toOcTree(const OccupancyGrid& grid, double t);

/**
 * An OctoMap as octomap_msgs/Octomap carries it: `id` the tree type, `data` the bytes of
 * OcTree::writeBinaryData (binary: occupied/free bits) or writeData (full: log-odds).
 */
struct OctomapBytes {
  std::string id = "OcTree";
  double resolution = 0.0;  ///< [m]
  std::string frame_id = "map";
  double stamp_s = 0.0;
  bool binary = true;
  std::vector<int8_t> data;
};
OctomapBytes octomapBytes(const octomap::OcTree& tree, bool binary);
/** Reads OctomapBytes back into a tree (what a subscriber does); throws on malformed data. */
std::unique_ptr<octomap::OcTree> treeFromBytes(const OctomapBytes& bytes);

/** A top view of the occupied cells: a cell per pixel, shade by the highest occupied cell. */
struct TopView {
  int width = 0, height = 0;
  double resolution = 0.0;                           ///< [m] per pixel
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< [m] x-y of pixel (0, 0)'s corner
  /** Row-major from the minimum y (as nav_msgs/OccupancyGrid): -1 unknown, 0 free, 100
   *  occupied (a column with an occupied cell between min_z and max_z). */
  std::vector<int8_t> occupancy;
  std::vector<float> max_occupied_z;  ///< [m] NaN where none
};
/** The columns of the grid at time t, cells with centre z in [min_z_m, max_z_m]. */
TopView topView(const OccupancyGrid& grid, double t, double min_z_m, double max_z_m);
/** Writes the top view as an 8-bit RGB PNG (north up): unknown white, free light grey,
 *  occupied shaded from blue (low) to red (high). Throws std::runtime_error naming the path. */
void writeTopViewPng(const TopView& view, const std::string& path);

/** Occupied cell centres at time t (the PCD and the ROS occupied-cells cloud). */
std::vector<Eigen::Vector3f> occupiedCenters(const OccupancyGrid& grid, double t);

/**
 * Writes dir/stem.bt (binary OctoMap), stem.ot (full), stem.pcd (occupied cell centres) and
 * stem_top.png; returns the paths. Throws std::runtime_error naming the path that failed.
 */
std::vector<std::string> writeMapFiles(const OccupancyGrid& grid, double t, const std::string& dir,
                                       const std::string& stem);

}  // namespace ins_ndt_fdie
