/** @brief OccupancyGrid -> octomap::OcTree, OctoMap wire bytes and map files (.bt .ot .pcd .png).
 */
#pragma once

#include "occupancy_grid.h"

#include <ins_ndt_fdie/map_types.h>

#include <octomap/OcTree.h>

#include <memory>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

/** The grid's known cells at time t as an OcTree (same resolution and sensor model; pruned). */
std::unique_ptr<octomap::OcTree> toOcTree(const OccupancyGrid& grid, double t);

/** The tree as octomap_msgs/Octomap carries it (OctomapBytes: map_types.h). */
OctomapBytes octomapBytes(const octomap::OcTree& tree, bool binary);
/** Reads OctomapBytes back into a tree (what a subscriber does); throws on malformed data. */
std::unique_ptr<octomap::OcTree> treeFromBytes(const OctomapBytes& bytes);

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
