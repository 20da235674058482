/**
 * @brief The dynamic map's outputs <-> ROS messages: OctoMap bytes <-> ins_ndt_fdie/Octomap
 * (octomap_msgs/Octomap's wire format), the 2D top view <-> nav_msgs/OccupancyGrid, cell
 * centres <-> sensor_msgs/PointCloud2 (float32 x y z). Each direction round-trip tested.
 */
#pragma once

#include "messages.h"

#include <ins_ndt_fdie/map_types.h>

#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/PointCloud2.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace ins_ndt_fdie::ros_conversions {

/** The message of an OctoMap's bytes: header from frame_id and stamp_s. */
ins_ndt_fdie_msgs::Octomap toRos(const OctomapBytes& bytes);
OctomapBytes fromRos(const ins_ndt_fdie_msgs::Octomap& m);

/**
 * A top view as an occupancy grid (-1 unknown, 0 free, 100 occupied; row-major from the minimum
 * y, as both store it); the grid's origin is pixel (0, 0)'s corner at height z_m.
 */
nav_msgs::OccupancyGrid toOccupancyGrid(const TopView& view, const std::string& frame_id,
                                        double stamp_s, double z_m = 0.0);
/** The inverse (max_occupied_z is not carried: NaN). Throws std::runtime_error if the grid's
 *  data does not have width x height cells or its origin is rotated. */
TopView fromOccupancyGrid(const nav_msgs::OccupancyGrid& m);

/** Points as an unordered PointCloud2 with float32 fields x, y, z (little endian, dense). */
sensor_msgs::PointCloud2 toPointCloud2(const std::vector<Eigen::Vector3f>& points,
                                       const std::string& frame_id, double stamp_s);
/** The x, y, z of any PointCloud2 with float32 x, y, z fields; throws std::runtime_error
 *  naming the field that is missing or not float32. */
std::vector<Eigen::Vector3f> fromPointCloud2(const sensor_msgs::PointCloud2& m);

}  // namespace ins_ndt_fdie::ros_conversions
