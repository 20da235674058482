/** @brief Plain data of a map plugin's outputs: OctoMap wire bytes and a 2D top view. */
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace ins_ndt_fdie {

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

}  // namespace ins_ndt_fdie
